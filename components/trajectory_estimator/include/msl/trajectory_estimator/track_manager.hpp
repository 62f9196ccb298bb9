// Multi-target manager (paper section 3.1): owns ball tracks, associates each frame's candidates, runs the ML
// fit then the EKF per track, rejects false positives, and predicts impact / goal crossing / apex. DDS-free:
// the node converts messages to these types and calls process_frame with image stamps. Its parts are units of
// their own: association.hpp (innovation, gates, assignment), rejection.hpp (false-positive tests), the fits
// (ml_estimator.hpp, ekf.hpp); this class is the lifecycle, and reports it as events.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "msl/geometry/camera_model.hpp"
#include "msl/geometry/pose.hpp"
#include "msl/geometry/pose_history.hpp"
#include "msl/trajectory_estimator/association.hpp"
#include "msl/trajectory_estimator/ekf.hpp"
#include "msl/trajectory_estimator/measurement.hpp"
#include "msl/trajectory_estimator/ml_estimator.hpp"
#include "msl/trajectory_estimator/params.hpp"
#include "msl/trajectory_estimator/predictions.hpp"
#include "msl/trajectory_estimator/rejection.hpp"
#include "msl/trajectory_estimator/types.hpp"

namespace msl::trajectory_estimator {

/// Lifecycle: tentative (collecting, no fit yet) -> ml (usable ML fit) -> ekf (filter running) -> lost.
enum class TrackPhase { kTentative, kMl, kEkf, kLost };
/// Motion of the current segment.
enum class TrackMotion { kAerial, kRolling };
/// What happened to a track (its life, for diagnostics and the report).
enum class TrackEventKind {
  kCreated,    ///< from an unassigned candidate
  kConfirmed,  ///< first usable ML fit: tentative -> ml
  kEkf,        ///< hand-off to the EKF (detail: "fit" or "last usable fit after <reason>")
  kSegment,    ///< new flight segment (detail: bounce | nis | ml_failures)
  kRejected,   ///< false positive (detail: the test; value and limit)
  kLost,       ///< no update for max_age_s
  kRemoved,    ///< forgotten (detail: timeout | lost | budget | clutter_limit | duplicate of <id>)
};

const char* to_string(TrackPhase phase);
const char* to_string(TrackMotion motion);
const char* to_string(TrackEventKind kind);

/// One lifecycle event of a track.
struct TrackEvent {
  TimeNs stamp = 0;
  std::uint32_t id = 0;
  TrackEventKind kind = TrackEventKind::kCreated;
  std::string detail;    ///< reason or test name (snake_case), empty when the kind says it all
  double value = 0.0;    ///< the deciding value (rejections: the test's value), else 0
  double limit = 0.0;    ///< the test's limit
  int measurements = 0;  ///< the track's measurements at the event
};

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
  std::uint64_t ml_unusable_solver = 0;      ///< Ceres found no usable solution
  std::uint64_t ml_unusable_cost = 0;        ///< chi2 above its quantile (not this motion model)
  std::uint64_t ml_unusable_covariance = 0;  ///< consistent but not yet observed well (sigma limits): waits
  std::uint64_t ml_first_dropped = 0;        ///< an inconsistent segment's first measurement dropped
  std::uint64_t ekf_from_last_fit = 0;       ///< hand-off from the last usable fit after a failed refit
  std::uint64_t tracks_evicted_budget = 0;   ///< an unfitted track removed to make room for a new one
  std::uint64_t clutter_forgotten = 0;       ///< rejected tracks dropped beyond max_clutter
  std::uint64_t tracks_merged = 0;           ///< a fitted track removed as the duplicate of an older one
  std::uint64_t tracks_absorbed = 0;         ///< a track of another view of a ball, merged into one fit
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
  double confidence = 0.0;              ///< 0..1: phase weight x fraction of recent NIS inside the 95% bound
  double drag_coefficient = 0.0;        ///< Cd of the flight (estimated or the prior; 0 ballistic)
  double drag_coefficient_sigma = 0.0;  ///< its 1-sigma (0 when not estimated)
  /// The fit's initial state at its reference time (paper 3.5: the EKF state, or the ML fit's) [m, m/s].
  StateEstimate initial;
};

/// Output of one frame.
struct FrameOutput {
  TimeNs stamp = 0;
  bool processed = false;           ///< false if the frame was dropped (see counters)
  std::vector<TrackOutput> tracks;  ///< ml / ekf tracks, and tracks that became lost in this frame
  std::vector<TrackEvent> events;   ///< lifecycle events of this frame
  ManagerCounters counters;         ///< this frame only
};

/// Multi-target ball track manager; copyable (copy = snapshot), no clock, no globals.
class TrackManager {
 public:
  /// Tracks are numbered from first_id (the node starts each process elsewhere, so that a respawned
  /// estimator never reuses an id a consumer still holds).
  explicit TrackManager(const EstimatorParams& params = EstimatorParams{}, std::uint32_t first_id = 1);

  /// One frame: predict, associate, update, prune, then outputs. camera_pose = T_world_camera at the image
  /// stamp (none: frame dropped and counted); pose_bias: its flight-constant error (a team's robot).
  FrameOutput process_frame(TimeNs stamp, const std::optional<geometry::Pose3>& camera_pose,
                            const geometry::PinholeCamera& camera,
                            const std::vector<BallCandidate>& candidates, double camera_yaw_rate_radps = 0.0,
                            const PoseBias& pose_bias = {});
  /// Same, with the camera pose looked up in a pose history at the image stamp.
  FrameOutput process_frame(TimeNs stamp, const geometry::PoseHistory& camera_poses,
                            const geometry::PinholeCamera& camera,
                            const std::vector<BallCandidate>& candidates);

  /// Outputs of the live tracks at stamp (also tracks listed in lost_ids).
  std::vector<TrackOutput> outputs(TimeNs stamp, const std::vector<std::uint32_t>& lost_ids) const;

  const ManagerCounters& counters() const { return counters_; }
  const EstimatorParams& params() const { return params_; }
  /// Every track held, clutter included.
  std::size_t track_count() const { return tracks_.size(); }
  /// Tracks that count against max_tracks (not rejected).
  std::size_t live_track_count() const;
  /// The ball's Cd as learned from the flights so far (the prior of the next flight's fit).
  const DragLearning& drag_learning() const { return drag_learning_; }
  void reset();

 private:
  struct Track {
    std::uint32_t id = 0;
    TrackPhase phase = TrackPhase::kTentative;
    TrackMotion motion = TrackMotion::kAerial;
    Rejection rejected;
    int segment = 0;
    std::vector<Measurement> segment_measurements;
    std::deque<Measurement> recent;        // last few, any segment (unfitted gating, re-segmentation)
    geometry::Pose3 segment_start_camera;  // camera pose at the segment's first measurement
    std::optional<MlResult> ml;            // last usable fit of the segment
    TimeNs ml_last_stamp = 0;              // stamp of the last measurement that fit used
    std::optional<MlResult> pending;       // consistent flight fit not yet usable: predicts, coasts
    int ml_failures = 0;
    std::optional<TrajectoryEkf> ekf;
    MotionModel model;
    TimeNs created = 0;
    TimeNs last_update = 0;
    TimeNs lost_since = 0;
    int total_measurements = 0;
    int consecutive_high_nis = 0;
    double last_nis = 0.0;
    bool confirmed = false;
    bool evicted = false;
    std::deque<double> recent_nis;
    std::optional<DragPrior> cd_prior;   // the Cd prior of the flight's fit
    std::optional<DragPrior> flight_cd;  // the filter's Cd, at its last update in the air
    bool is_clutter() const { return static_cast<bool>(rejected); }
  };

  /// One frame's inputs: stamp, camera pose and the candidates' measurements.
  struct Frame {
    TimeNs stamp = 0;
    geometry::Pose3 pose;
    std::vector<Measurement> measurements;
  };

  // The steps of a frame (process_frame calls them in this order); no per-frame state is kept in members.
  Frame measure(TimeNs stamp, const geometry::Pose3& pose, const geometry::PinholeCamera& camera,
                const std::vector<BallCandidate>& candidates, double yaw_rate, const PoseBias& pose_bias,
                FrameOutput* out) const;
  std::vector<TrackPrediction> predict(const Frame& frame, FrameOutput* out);
  /// Track `t` (index in tracks_) seen from `camera` at `stamp`: predicted measurement and H P H^T.
  TrackPrediction predict_measurement(const Track& t, std::size_t index, TimeNs stamp,
                                      const Eigen::Vector3d& camera) const;
  std::vector<int> associate(const Frame& frame, const std::vector<TrackPrediction>& predictions) const;
  void update(const Frame& frame, const std::vector<int>& assignment, FrameOutput* out);
  void merge_duplicates(TimeNs stamp, FrameOutput* out);
  std::vector<std::uint32_t> prune(TimeNs stamp, FrameOutput* out);

  void update_track(Track& t, const Measurement& m, const Frame& frame, FrameOutput* out);
  void try_ml(Track& t, const Frame& frame, FrameOutput* out);
  Track& absorb_other_views(Track& t, const Frame& frame, FrameOutput* out);
  void reject(Track& t, const Rejection& r, TimeNs stamp, FrameOutput* out);
  void start_ekf(Track& t, TimeNs stamp, const std::string& why, FrameOutput* out);
  EkfUpdateResult ekf_update(Track& t, const Measurement& m, FrameOutput* out);
  void maybe_bounce(Track& t, TimeNs stamp, FrameOutput* out);
  void new_segment_from_recent(Track& t, int count, const geometry::Pose3& pose, TimeNs stamp,
                               const char* why, FrameOutput* out);
  std::optional<std::size_t> eviction_candidate(TimeNs stamp) const;
  StateEstimate track_estimate(const Track& t, TimeNs stamp) const;
  void event(FrameOutput* out, TimeNs stamp, const Track& t, TrackEventKind kind, std::string detail = {},
             double value = 0.0, double limit = 0.0) const;
  /// A finished track's flight teaches the learned Cd; the flight fits take the new prior.
  void learn_drag(const Track& t);
  void use_drag_prior(const DragPrior& prior);

  EstimatorParams params_;
  DragLearning drag_learning_;
  MlEstimator ml_flight_;
  MlEstimator ml_rolling_;
  MotionModel flight_model_;
  MotionModel rolling_model_;
  double association_gate_ = 0.0;
  double segment_nis_threshold_ = 0.0;
  double nis_95_ = 0.0;
  std::vector<Track> tracks_;
  std::uint32_t first_id_ = 1;
  std::uint32_t next_id_ = 1;
  std::optional<TimeNs> last_stamp_;
  ManagerCounters counters_;
};

}  // namespace msl::trajectory_estimator
