// Multi-target manager (paper section 3.1): owns ball tracks, associates each frame's candidates, runs the ML
// fit then the EKF per track, rejects false positives, and predicts impact / goal crossing / apex. DDS-free:
// the node converts messages to these types and calls process_frame (or predict/associate/update/prune) with
// image stamps.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "msl/geometry/camera_model.hpp"
#include "msl/geometry/pose.hpp"
#include "msl/geometry/pose_history.hpp"
#include "msl/trajectory_estimator/ekf.hpp"
#include "msl/trajectory_estimator/measurement.hpp"
#include "msl/trajectory_estimator/ml_estimator.hpp"
#include "msl/trajectory_estimator/params.hpp"
#include "msl/trajectory_estimator/predictions.hpp"
#include "msl/trajectory_estimator/types.hpp"

namespace msl::trajectory_estimator {

/// Lifecycle: tentative (collecting, no fit yet) -> ml (usable ML fit) -> ekf (filter running) -> lost.
enum class TrackPhase { kTentative, kMl, kEkf, kLost };
/// Motion of the current segment.
enum class TrackMotion { kAerial, kRolling };
/// Why a track was rejected as a false positive.
enum class RejectReason { kNone, kOutsideField, kStatic, kMovesWithCamera, kNotBallistic };

const char* to_string(TrackPhase phase);
const char* to_string(TrackMotion motion);
const char* to_string(RejectReason reason);

/// Counters (diagnostics as data); per frame in FrameOutput, cumulative in TrackManager::counters().
struct ManagerCounters {
  std::uint64_t frames_processed = 0;
  std::uint64_t frames_dropped_no_pose = 0;       ///< no (valid) camera pose at the image stamp
  std::uint64_t frames_dropped_out_of_order = 0;  ///< stamp <= previous processed stamp
  std::uint64_t candidates_in = 0;
  std::uint64_t candidates_over_limit = 0;  ///< beyond max_candidates_per_frame (lowest score dropped)
  std::uint64_t candidates_non_finite = 0;
  std::uint64_t candidates_bad_radius = 0;
  std::uint64_t candidates_outside_image = 0;
  std::uint64_t candidates_undistort_failed = 0;
  std::uint64_t candidates_sigma_defaulted = 0;  ///< accepted, sigma replaced by the parameter default
  std::uint64_t candidates_associated = 0;
  std::uint64_t tracks_created = 0;
  std::uint64_t tracks_not_created_limit = 0;  ///< unassigned candidate but max_tracks reached
  std::uint64_t tracks_confirmed = 0;          ///< first usable ML fit
  std::uint64_t tracks_rejected_outside_field = 0;
  std::uint64_t tracks_rejected_static = 0;
  std::uint64_t tracks_rejected_moves_with_camera = 0;
  std::uint64_t tracks_rejected_not_ballistic = 0;
  std::uint64_t tracks_lost = 0;
  std::uint64_t tracks_pruned = 0;
  std::uint64_t ml_fits = 0;
  std::uint64_t ml_fits_unusable = 0;
  std::uint64_t ekf_updates = 0;
  std::uint64_t ekf_gated = 0;             ///< associated but NIS above the EKF gate
  std::uint64_t segments_from_nis = 0;     ///< new segment after repeated large NIS (kick, collision)
  std::uint64_t segments_from_bounce = 0;  ///< new segment at a predicted floor bounce

  ManagerCounters& operator+=(const ManagerCounters& o);
};

/// Per-track output of a frame; the state is at the image stamp.
struct TrackOutput {
  std::uint32_t id = 0;
  TrackPhase phase = TrackPhase::kTentative;
  TrackMotion motion = TrackMotion::kAerial;
  int segment = 0;                  ///< flight segment index (bounces / new kicks increment it)
  StateEstimate estimate;           ///< at the image stamp, world [m, m/s]
  int measurements = 0;             ///< measurements in the current segment
  int total_measurements = 0;       ///< over the track's life
  bool updated = false;             ///< a candidate was associated in this frame
  double nis = 0.0;                 ///< NIS of this frame's update (ekf), else 0
  double ml_normalized_cost = 0.0;  ///< chi2 / (3N - 6) of the last ML fit
  std::optional<ImpactPrediction> impact;
  std::optional<GoalCrossing> goal_crossing;
  std::optional<ApexPrediction> apex;
  double confidence = 0.0;  ///< 0..1: phase weight x fraction of recent NIS inside the 95% bound
};

/// Output of one frame.
struct FrameOutput {
  TimeNs stamp = 0;
  bool processed = false;           ///< false if the frame was dropped (see counters)
  std::vector<TrackOutput> tracks;  ///< ml / ekf tracks, and tracks that became lost in this frame
  ManagerCounters counters;         ///< this frame only
};

/// Multi-target ball track manager; copyable (copy = snapshot), no clock, no globals.
class TrackManager {
 public:
  explicit TrackManager(const EstimatorParams& params = EstimatorParams{});

  /// One frame: predict, associate, update, prune, then outputs. camera_pose = T_world_camera at the image
  /// stamp (none: frame dropped and counted).
  FrameOutput process_frame(TimeNs stamp, const std::optional<geometry::Pose3>& camera_pose,
                            const geometry::PinholeCamera& camera,
                            const std::vector<BallCandidate>& candidates);
  /// Same, with the camera pose looked up in a pose history at the image stamp.
  FrameOutput process_frame(TimeNs stamp, const geometry::PoseHistory& camera_poses,
                            const geometry::PinholeCamera& camera,
                            const std::vector<BallCandidate>& candidates);

  // The four steps, for callers that need them separately (process_frame calls them in this order).
  /// Converts candidates to measurements (bounded, bad ones counted) and predicts every track at stamp.
  void predict(TimeNs stamp, const geometry::Pose3& camera_pose, const geometry::PinholeCamera& camera,
               const std::vector<BallCandidate>& candidates, ManagerCounters* counters);
  /// Gated global assignment of the predicted measurements to tracks (Hungarian). Returns per measurement the
  /// track index or -1.
  std::vector<int> associate(ManagerCounters* counters);
  /// Applies associated measurements (ML fits, EKF updates, rejections, segments) and starts new tracks.
  void update(const std::vector<int>& assignment, ManagerCounters* counters);
  /// Ages tracks (tentative timeout, lost, removal); returns ids that became lost in this frame.
  std::vector<std::uint32_t> prune(TimeNs stamp, ManagerCounters* counters);

  /// Outputs of the live tracks at stamp (also tracks listed in lost_ids).
  std::vector<TrackOutput> outputs(TimeNs stamp, const std::vector<std::uint32_t>& lost_ids) const;

  const ManagerCounters& counters() const { return counters_; }
  const EstimatorParams& params() const { return params_; }
  std::size_t track_count() const { return tracks_.size(); }
  void reset();

 private:
  struct Track {
    std::uint32_t id = 0;
    TrackPhase phase = TrackPhase::kTentative;
    TrackMotion motion = TrackMotion::kAerial;
    RejectReason rejected = RejectReason::kNone;
    int segment = 0;
    std::vector<Measurement> segment_measurements;
    std::deque<Measurement> recent;        // last few, any segment (tentative gating, re-segmentation)
    geometry::Pose3 segment_start_camera;  // camera pose at the segment's first measurement
    std::optional<MlResult> ml;
    int ml_failures = 0;
    std::optional<TrajectoryEkf> ekf;
    MotionModel model;
    TimeNs created = 0;
    TimeNs last_update = 0;
    TimeNs lost_since = 0;
    int total_measurements = 0;
    int consecutive_high_nis = 0;
    double last_nis = 0.0;
    bool updated_this_frame = false;
    bool confirmed = false;
    std::deque<double> recent_nis;
    // Per-frame prediction (set by predict()).
    bool has_prediction = false;
    Eigen::Vector3d predicted_z = Eigen::Vector3d::Zero();
    Eigen::Matrix3d predicted_cov = Eigen::Matrix3d::Zero();
  };

  void predict_track(Track& t) const;
  void update_track(Track& t, const Measurement& m, ManagerCounters* counters);
  void try_ml(Track& t, ManagerCounters* counters);
  bool check_rejection(Track& t, ManagerCounters* counters);
  void start_ekf(Track& t);
  void maybe_bounce(Track& t, TimeNs stamp, ManagerCounters* counters);
  void new_segment_from_recent(Track& t, int count);
  StateEstimate track_estimate(const Track& t, TimeNs stamp) const;
  double tentative_cost(const Track& t, const Measurement& m) const;
  double static_cost(const Track& t, const Measurement& m) const;

  EstimatorParams params_;
  MlEstimator ml_flight_;
  MlEstimator ml_rolling_;
  MotionModel flight_model_;
  MotionModel rolling_model_;
  double association_gate_ = 0.0;
  double segment_nis_threshold_ = 0.0;
  double nis_95_ = 0.0;
  double static_speed_chi2_ = 0.0;
  std::vector<Track> tracks_;
  std::uint32_t next_id_ = 1;
  std::optional<TimeNs> last_stamp_;
  ManagerCounters counters_;
  // Current frame.
  TimeNs frame_stamp_ = 0;
  geometry::Pose3 frame_pose_;
  std::vector<Measurement> frame_measurements_;
};

}  // namespace msl::trajectory_estimator
