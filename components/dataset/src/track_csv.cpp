#include "msl/dataset/track_csv.hpp"

#include <cmath>
#include <cstdio>

namespace msl::dataset {

const char* const kTrackCsvHeader =
    "#timestamp [ns],track_id,phase,measurements,p_x [m],p_y [m],p_z [m],v_x [m s^-1],v_y [m s^-1],"
    "v_z [m s^-1],impact_timestamp [ns],impact_x [m],impact_y [m],impact_sigma_x [m],impact_sigma_y [m],"
    "nis,confidence,segment,motion,drag_coefficient,drag_coefficient_sigma";

const char* track_phase_name(std::uint8_t phase) {
  switch (phase) {
    case 0:
      return "tentative";
    case 1:
      return "ml";
    case 2:
      return "ekf";
    default:
      return "lost";
  }
}

const char* track_motion_name(std::uint8_t motion) { return motion == 1 ? "rolling" : "aerial"; }

std::string track_csv_line(const TrackCsvRow& r) {
  char b[512];
  std::string out;
  std::snprintf(b, sizeof b, "%lld,%u,%s,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,", static_cast<long long>(r.stamp),
                r.id, track_phase_name(r.phase), r.measurements, r.p[0], r.p[1], r.p[2], r.v[0], r.v[1],
                r.v[2]);
  out += b;
  if (r.impact) {
    std::snprintf(b, sizeof b, "%lld,%.6f,%.6f,%.6f,%.6f,", static_cast<long long>(r.impact->stamp),
                  r.impact->x_m, r.impact->y_m, r.impact->sigma_x_m, r.impact->sigma_y_m);
    out += b;
  } else {
    out += ",,,,,";
  }
  std::snprintf(b, sizeof b, "%.4f,%.4f,%d,%s,%.4f,%.4f", r.nis, r.confidence, r.segment,
                track_motion_name(r.motion), r.drag_coefficient, r.drag_coefficient_sigma);
  out += b;
  return out;
}

}  // namespace msl::dataset
