// Metrics of an offline run (msl-eval): the per-flight judgement of FlightEvaluator (the same table
// msl_sim_report prints for a live run), detection counts, false tracks over the whole run and NIS
// consistency; plus the writers of tracks.csv (DATASET.md track format) and metrics.json. DDS-free.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "msl/evaluation/flight_evaluator.hpp"
#include "msl/evaluation/offline_run.hpp"

namespace msl::evaluation {

/// Summary of normalised innovation squared values (3 dof: mean 3, 95 % inside [0.216, 9.35]).
struct NisStats {
  std::size_t count = 0;
  double mean = 0.0;
  double median = 0.0;
  double p95 = 0.0;
  double fraction_inside = 0.0;  ///< share inside [lower, upper]
  double lower = 0.0;            ///< chi-square(3) 2.5 % quantile
  double upper = 0.0;            ///< chi-square(3) 97.5 % quantile
};
/// Stats of a set of NIS values against the two-sided 95 % chi-square(dof) interval.
NisStats nis_stats(std::vector<double> values, double dof = 3.0);

/// Detector counts over the run.
struct DetectionStats {
  std::size_t frames = 0;                  ///< images read
  std::size_t frames_processed = 0;        ///< with a camera pose (the estimator ran)
  std::size_t frames_unreadable = 0;       ///< images the dataset source skipped
  std::size_t frames_with_candidates = 0;  ///< at least one candidate
  std::size_t candidates = 0;              ///< all candidates
  std::size_t ball_visible_frames = 0;     ///< the true ball projects into the image (truth only)
  std::size_t ball_detected_frames = 0;    ///< ... and a candidate matched it
  std::size_t other_candidates = 0;        ///< candidates not matching the true ball (truth only)
};

/// How the ball candidates measure the true ball (truth only): the range from the radius and the bearing of
/// the centre against the true ball seen from the fused camera pose. A range bias that depends on the range
/// is what a fitted Cd absorbs; this separates the detector's share from the estimator's.
struct MeasurementStats {
  std::size_t count = 0;  ///< candidates matched to a ball in flight (ball_in_flight), with a camera pose
  double radius_error_mean_px = 0.0;  ///< fitted radius - true silhouette radius [px]
  double radius_error_median_px = 0.0;
  double radius_error_mean_fraction = 0.0;  ///< ... over the true radius [-]
  double range_error_mean_fraction = 0.0;   ///< (range from the radius - true range) / true range [-]
  double range_error_median_fraction = 0.0;
  double range_normalized_mean = 0.0;      ///< range error / its sigma (the estimator's R_k) [-]
  double range_normalized_rms = 0.0;       ///< ~1 when the sigmas are honest [-]
  double bearing_error_median_mrad = 0.0;  ///< angle between measured and true ray [mrad]
  double bearing_error_p95_mrad = 0.0;
};

/// One line: "39 candidates of the ball in flight: range from the radius -0.25 % (median, -0.36 % mean,
/// 0.65 of its sigma RMS), bearing 0.28 mrad (median)"; empty without candidates.
std::string describe(const MeasurementStats& s);

/// One flight: the evaluator's result plus the detection-relative timing.
struct FlightMetrics {
  FlightResult result;
  /// Frames since the kick (as frames_to_confirm) of the first frame whose candidates hold the ball; -1:
  /// never detected.
  int first_detection_frame = -1;
  /// frames_to_confirm - first_detection_frame + 1 (the detection frame counts as 1); -1: no track.
  int frames_from_detection = -1;
};

/// A confirmed track over the whole run.
struct TrackSummary {
  std::uint32_t id = 0;
  TimeNs first_confirmed = 0;
  TimeNs last_update = 0;
  int confirmed_updates = 0;  ///< frames in phase ml or ekf
  int near_ball = 0;          ///< of them, within the match radius of the true ball (truth only)
  bool ball = false;          ///< followed a flight, or stayed near the true ball most of its life
};

/// One track's life from its events: when it was created, what happened, why it ended.
struct TrackLife {
  std::uint32_t id = 0;
  TimeNs created = 0;
  bool confirmed = false;
  std::vector<trajectory_estimator::TrackEvent> events;
  std::string end;  ///< "rejected static (value 0.04, limit 3)", "lost", "removed budget", ... or "open"
};
/// The lives of every track of a run, by id.
std::vector<TrackLife> track_lives(const RunResult& run);
/// A readable line for one event: "rejected static: value 0.043 limit 3".
std::string describe(const trajectory_estimator::TrackEvent& e);

struct Metrics {
  bool has_truth = false;
  double match_radius_m = 1.0;
  std::vector<FlightMetrics> flights;
  std::vector<TrackSummary> confirmed_tracks;
  std::vector<std::uint32_t> false_tracks;  ///< confirmed tracks that were not the ball, whole run
  DetectionStats detection;
  MeasurementStats measurement;
  NisStats nis_all;              ///< every EKF update of every track
  NisStats nis_ball;             ///< EKF updates of tracks that were the ball
  std::string table;             ///< FlightEvaluator::report(): the msl_sim_report table
  std::vector<TrackLife> lives;  ///< every track's life (created, phase changes, why it ended)
  /// Fused camera pose at the image stamps against the truth (frames with robot truth only).
  struct PoseError {
    int frames = 0;
    double rotation_median_mrad = 0.0, rotation_p95_mrad = 0.0, rotation_max_mrad = 0.0;
    double position_median_m = 0.0, position_max_m = 0.0;
  } camera_pose;
};

/// Judges a run. Truth reaches the evaluator just ahead of each frame (every sample up to the frame stamp
/// and the next one), as /sim/ball_truth leads /ball/tracks in a live run. frame_period > 0: frames after a
/// kick are camera periods (a team's fused track has a frame per robot per period).
Metrics compute_metrics(const RunResult& run, double match_radius_m = 1.0, TimeNs frame_period = 0);

/// tracks.csv (DATASET.md "Track output"), plus the columns nis, confidence, segment, motion,
/// drag_coefficient, drag_coefficient_sigma.
void write_tracks_csv(std::ostream& out, const RunResult& run);
/// metrics.json (numbers in SI units; null where a value does not exist).
std::string metrics_json(const Metrics& m, const RunResult& run);

}  // namespace msl::evaluation
