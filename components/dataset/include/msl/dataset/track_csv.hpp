// The track CSV (msl-eval's tracks.csv, msl-export --csv): one row per track per frame, one header, the phase
// and motion names of msl_msgs/BallTrack's PHASE_* / MOTION_* codes. DDS-free.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "msl/common/time.hpp"

namespace msl::dataset {

/// Header line (no newline).
extern const char* const kTrackCsvHeader;

struct TrackCsvImpact {
  TimeNs stamp = 0;
  double x_m = 0.0, y_m = 0.0, sigma_x_m = 0.0, sigma_y_m = 0.0;
};

struct TrackCsvRow {
  TimeNs stamp = 0;  ///< the frame (image) stamp
  std::uint32_t id = 0;
  std::uint8_t phase = 0;  ///< BallTrack PHASE_*: 0 tentative, 1 ml, 2 ekf, 3 lost
  int measurements = 0;
  double p[3] = {0, 0, 0};
  double v[3] = {0, 0, 0};
  std::optional<TrackCsvImpact> impact;
  double nis = 0.0;
  double confidence = 0.0;
  int segment = 0;
  std::uint8_t motion = 0;  ///< BallTrack MOTION_*: 0 aerial, 1 rolling
  double drag_coefficient = 0.0;
  double drag_coefficient_sigma = 0.0;
};

/// "tentative" | "ml" | "ekf" | "lost" (any other code: "lost").
const char* track_phase_name(std::uint8_t phase);
/// "aerial" | "rolling".
const char* track_motion_name(std::uint8_t motion);
/// One row (no newline).
std::string track_csv_line(const TrackCsvRow& row);

}  // namespace msl::dataset
