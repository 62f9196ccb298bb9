// Differential-drive robot motion with a rotating upper body (kicker), integrated once from the scenario
// path.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "msl/common/time.hpp"
#include "msl/geometry/pose.hpp"
#include "msl/scene/scenario.hpp"

namespace msl::scene {

/// Ground truth of the robot at one time.
struct RobotTruth {
  geometry::PlanarPose pose;    ///< base_link in world [m, m, rad]
  double v_mps = 0.0;           ///< forward speed of base_link
  double omega_radps = 0.0;     ///< yaw rate of base_link
  double accel_mps2 = 0.0;      ///< forward acceleration (dv/dt)
  double left_wheel_rad = 0.0;  ///< cumulative wheel angle since time zero
  double right_wheel_rad = 0.0;
  double kicker_rad = 0.0;  ///< upper-body angle relative to base_link (paper eq. 1)
  double kicker_rate_radps = 0.0;
};

/// Ideal IMU in base_link (identity mounting at the wheelbase centre): angular velocity [rad/s] and specific
/// force [m/s^2] (gravity reaction included: +g on z at rest).
struct ImuTruth {
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d specific_force_mps2 = Eigen::Vector3d::Zero();
};

/// Robot trajectory for one scenario on [0, horizon]; after the path the robot stands still.
class RobotMotion {
 public:
  RobotMotion(const RobotMotionSpec& spec, double horizon_s, double gravity_mps2 = 9.81);

  /// Truth at t ns after scenario time zero (linear interpolation of a 1 kHz table; kicker analytic).
  RobotTruth truth(TimeNs t) const;
  /// Ideal IMU reading at t.
  ImuTruth imu(TimeNs t) const;
  /// Kicker angle [rad] and rate [rad/s] at t_s (smoothstep between keyframes).
  void kicker(double t_s, double* angle_rad, double* rate_radps) const;
  const RobotMotionSpec& spec() const { return spec_; }

 private:
  void commands(double t_s, double* v, double* omega, double* dv) const;
  RobotMotionSpec spec_;
  double gravity_ = 9.81;
  double dt_ = 0.001;
  std::vector<RobotTruth> table_;
};

}  // namespace msl::scene
