// Offline run of the perception cores on a DATASET.md folder (msl-eval): images -> ball detector, joints0 +
// imu0 -> nav fuser, candidates + camera poses -> trajectory estimator, as fast as the CPU allows. DDS-free;
// no clock is read: the stamps of the dataset are the only time. The result keeps every frame's candidates
// and track outputs so metrics, tracks.csv and the HTML report are computed from data afterwards.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "msl/ball_detector/ball_detector.hpp"
#include "msl/camera_driver/camera_driver.hpp"
#include "msl/common/time.hpp"
#include "msl/geometry/camera_model.hpp"
#include "msl/geometry/pose.hpp"
#include "msl/nav_fuser/params.hpp"
#include "msl/nav_fuser/types.hpp"
#include "msl/trajectory_estimator/params.hpp"
#include "msl/trajectory_estimator/track_manager.hpp"

namespace msl::evaluation {

/// A dataset folder that cannot be evaluated: what() names the file (and line where known).
class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a dataset folder says about its robot and sensors (the dataset counterpart of a scenario file).
/// Optional fields are absent when the folder does not give them; the component configs apply then.
struct DatasetInfo {
  std::string root;
  camera_driver::CameraCalibration camera;                ///< cam0/sensor.yaml
  std::optional<std::array<double, 16>> T_kicker_camera;  ///< cam0/sensor.yaml T_BS, row-major
  std::optional<double> wheel_radius_m;                   ///< joints0/sensor.yaml wheel_radius [m]
  std::optional<double> wheel_separation_m;               ///< joints0/sensor.yaml wheel_separation [m]
  std::optional<std::uint32_t> encoder_ticks_per_rev;     ///< joints0/sensor.yaml (0 = continuous)
  std::optional<double> gyro_noise_density;               ///< imu0/sensor.yaml [rad/s/sqrt(Hz)]
  std::optional<double> gyro_random_walk;                 ///< imu0/sensor.yaml [rad/s^2/sqrt(Hz)]
  std::optional<geometry::PlanarPose> initial_pose;       ///< robot.yaml x, y [m], theta [rad]
  double camera_rate_hz = 30.0;                           ///< cam0/sensor.yaml rate_hz
  std::string name;                                       ///< robot.yaml `scenario`, else the folder name
};

/// Reads cam0/sensor.yaml (required), joints0/sensor.yaml, imu0/sensor.yaml and robot.yaml (optional).
DatasetInfo load_dataset_info(const std::string& root);
/// Overrides in the fuser parameters what the dataset knows: initial pose, wheel geometry and encoder
/// resolution, gyro noise, camera mount (as nav_fuser's apply_scenario does for a scenario).
void apply_dataset(const DatasetInfo& info, nav_fuser::NavFuserParams* params);
/// PinholeCamera of a calibration (k1 k2 p1 p2 k3).
geometry::PinholeCamera pinhole_camera(const camera_driver::CameraCalibration& c);

/// Ground truth of the ball (ball0/data.csv), world frame [m, m/s].
struct BallTruth {
  TimeNs stamp = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};
/// Ground truth of the robot (robot0/data.csv): base_link in world [m, rad].
struct RobotTruth {
  TimeNs stamp = 0;
  geometry::PlanarPose pose;
};
/// ball0 / robot0 of a dataset folder (none: empty); throw DatasetError.
/// Ground truth of ball `ball` (ball<N>/data.csv); empty when the dataset has none.
std::vector<BallTruth> load_ball_truth(const std::string& root, int ball = 0);
std::vector<RobotTruth> load_robot_truth(const std::string& root);
/// The kicker (upper-body) joint angle of joints0 [ns, rad].
struct KickerSample {
  TimeNs stamp = 0;
  double angle_rad = 0.0;
};
/// joints0/data.csv's kicker column; throws DatasetError.
std::vector<KickerSample> load_kicker_samples(const std::string& root);
/// The true camera pose T_world_camera at t (paper eq. 1-2): robot0 truth and the kicker joint interpolated,
/// through cam0's mount (T_BS); none without truth bracketing t, joints or a mount.
std::optional<geometry::Pose3> true_camera_pose(const DatasetInfo& info, const std::vector<RobotTruth>& robot,
                                                const std::vector<KickerSample>& kicker, TimeNs t);
/// The ball flies unless it rests or rolls: centre within 1 mm of ball_radius_m above the floor and no
/// vertical speed (1 mm/s). The truth files carry no phase; this is the scene's Flight phase.
bool ball_in_flight(const BallTruth& s, double ball_radius_m);
/// Linear interpolation of a time-ordered truth at t; none outside it.
std::optional<BallTruth> interpolate_truth(const std::vector<BallTruth>& truth, TimeNs t);

/// One detector candidate of a frame, and whether it is the true ball.
struct CandidateRecord {
  double u_px = 0.0, v_px = 0.0, radius_px = 0.0;
  double score = 0.0;
  bool ball = false;    ///< within the match distance of a true ball's projection
  int ball_index = -1;  ///< which ball (0: ball0, ...); -1: none
  double centre_sigma_px = 0.0, radius_sigma_px = 0.0;  ///< the detector's (what a team estimator gets)
};

/// Everything that happened in one camera frame.
struct FrameRecord {
  TimeNs stamp = 0;
  bool processed = false;  ///< the estimator had a camera pose (else the frame was dropped and counted)
  std::vector<CandidateRecord> candidates;
  std::optional<Eigen::Vector2d> true_ball_px;  ///< the true ball projected with the fused pose, if in view
  std::optional<Eigen::Vector3d> camera_position;  ///< fused camera position in world [m]
  std::optional<geometry::Pose3> camera_pose;      ///< fused T_world_camera at the stamp
  /// Fused camera pose at the image stamp against the true one (robot0 truth, the kicker joint, the mount):
  /// rotation angle [rad] and position error [m]; none without robot truth.
  std::optional<double> camera_rotation_error_rad;
  std::optional<double> camera_position_error_m;
  std::vector<trajectory_estimator::TrackOutput> tracks;  ///< the estimator's outputs (ml, ekf, lost)
};

/// Everything the run needs (the three component configs plus the dataset's overrides, already applied).
struct OfflineConfig {
  ball_detector::DetectorParams detector;
  bool detector_calibrated =
      true;  ///< the detector fits with cam0's camera model (as the node with camera_info)
  nav_fuser::NavFuserParams nav;
  trajectory_estimator::EstimatorParams estimator;
  /// A candidate counts as the ball when its centre is this close to the true ball's projection, or within
  /// half the projected radius if that is larger [px].
  double ball_match_px = 6.0;
  /// Ball truth from this folder instead of the dataset's (a team's top folder), its stamps plus
  /// ball_truth_offset_ns (the robot's clock offset: the truth is on the team clock).
  std::string ball_truth_root;
  TimeNs ball_truth_offset_ns = 0;
};

/// Result of a run: frame records, truth (empty when the dataset has none) and the cores' counters.
struct RunResult {
  DatasetInfo info;
  std::vector<FrameRecord> frames;
  std::vector<BallTruth> ball_truth;                     ///< ball0
  std::vector<std::vector<BallTruth>> other_ball_truth;  ///< ball1, ball2, ...: balls in flight at once
  std::vector<RobotTruth> robot_truth;
  trajectory_estimator::ManagerCounters estimator;
  std::vector<trajectory_estimator::TrackEvent> events;  ///< every track's lifecycle, in frame order
  nav_fuser::NavDiagnostics nav;
  std::size_t frames_unreadable = 0;    ///< images the dataset source skipped
  std::vector<std::string> unreadable;  ///< why each was skipped ("unreadable or corrupt image PATH")
  std::size_t imu_samples = 0, joint_samples = 0;
  double ball_radius_m = 0.11;  ///< from the estimator physics
};

/// Every ball's truth, ball0 first (run.ball_truth, then run.other_ball_truth).
std::vector<const std::vector<BallTruth>*> ball_truths(const RunResult& run);

/// Runs detector, fuser and estimator over the whole dataset. Sensor samples are fed in stamp order
/// (joints first at equal stamps) until the fuser's camera history reaches the frame stamp, as the live
/// estimator waits for the pose at the image stamp. Throws DatasetError.
RunResult run_dataset(const std::string& root, const OfflineConfig& config);

}  // namespace msl::evaluation
