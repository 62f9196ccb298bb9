// Ground truth of a whole scenario at any time: ball, robot (pose, wheels, kicker), IMU and camera pose.
// This is the API robot_sim and the camera driver use; all times are TimeNs relative to scenario time zero.
#pragma once

#include <optional>
#include <vector>

#include "msl/common/time.hpp"
#include "msl/geometry/camera_model.hpp"
#include "msl/geometry/pose.hpp"
#include "msl/scene/ball_physics.hpp"
#include "msl/scene/robot_motion.hpp"
#include "msl/scene/scenario.hpp"

namespace msl::scene {

/// A sphere as seen by the camera: its exact outline (the distorted projection of the tangent cone)
/// summarised by the least-squares circle through it, which is what an ideal circle detector reports.
struct SphereProjection {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();          ///< projection of the sphere centre [px]
  Eigen::Vector2d outline_centre_px = Eigen::Vector2d::Zero();  ///< centre of the outline circle fit [px]
  double outline_radius_px = 0.0;                               ///< radius of the outline circle fit [px]
  double depth_m = 0.0;                                         ///< centre z in the camera optical frame
  double distance_m = 0.0;                                      ///< camera centre to sphere centre
};

/// Projects a sphere (centre in the camera optical frame [m], radius [m]); none if any part of it is behind
/// the camera or the camera is inside it.
std::optional<SphereProjection> project_sphere(const geometry::PinholeCamera& camera,
                                               const Eigen::Vector3d& centre_camera_m, double radius_m);

/// Deterministic ground truth for one scenario. Copyable; owns its pre-integrated trajectories.
class SceneSimulator {
 public:
  explicit SceneSimulator(Scenario scenario);

  const Scenario& scenario() const { return scenario_; }
  /// Ball centre state (world) at t: ball 0 (`ball`, `kicks`) or one of `other_balls` (1, 2, ...).
  BallState ball(TimeNs t, int index = 0) const {
    return balls_.at(static_cast<std::size_t>(index)).state(t);
  }
  int ball_count() const { return static_cast<int>(balls_.size()); }
  /// Radius, colour and rest position of ball `index`.
  const BallSpec& ball_spec(int index = 0) const;
  /// Kicks of ball `index`, sorted by time.
  const std::vector<Kick>& ball_kicks(int index = 0) const;
  /// Robot pose, speeds, wheel angles and kicker angle at t.
  RobotTruth robot(TimeNs t) const { return robot_.truth(t); }
  /// Ideal IMU (base_link) at t.
  ImuTruth imu(TimeNs t) const { return robot_.imu(t); }
  /// T_world_camera at t (paper eq. 1-2 through msl::geometry::camera_pose_in_world).
  geometry::Pose3 camera_pose(TimeNs t) const;
  /// T_kicker_camera (calibration).
  const geometry::Pose3& kicker_camera_pose() const { return kicker_camera_; }
  const geometry::PinholeCamera& camera() const { return camera_; }
  /// Exposure mid-point of frame k (k / rate_hz).
  TimeNs frame_time(int k) const;
  /// The stamp the camera records for frame k: frame_time(k) plus the scenario's stamp jitter
  /// (camera.stamp_jitter_s, deterministic per seed and frame).
  TimeNs recorded_stamp(int k) const;
  /// Frame k is dropped by the camera (camera.drop_fraction, deterministic per seed and frame).
  bool frame_dropped(int k) const;
  int frame_count() const { return scenario_.frame_count(); }

 private:
  Scenario scenario_;
  std::vector<BallSimulator> balls_;
  RobotMotion robot_;
  geometry::PinholeCamera camera_;
  geometry::Pose3 kicker_camera_;
};

}  // namespace msl::scene
