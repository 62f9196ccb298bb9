// Samples the nav fuser is fed (each carries its own sensor time stamp) and what it returns, as plain data.
// Frames: world (field centre, x towards the opponent goal, z up); base_link (wheelbase centre on the floor,
// x forward, z up); kicker (upper body, rotated about z by the kicker joint); camera (optical: z forward,
// x right, y down).
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "msl/common/time.hpp"
#include "msl/geometry/pose.hpp"

namespace msl::nav_fuser {

/// One IMU sample (sensor_msgs/Imu), axes of base_link.
struct ImuSample {
  TimeNs stamp = 0;                                      ///< sample time [ns]
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  ///< angular rate [rad/s]; only z is fused
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  ///< specific force [m/s^2]; checked, not fused
};

/// One joint sample (sensor_msgs/JointState mapped by joint name).
struct JointSample {
  TimeNs stamp = 0;            ///< sample time [ns]
  double left_wheel_rad = 0;   ///< cumulative left wheel angle, positive drives the robot forward [rad]
  double right_wheel_rad = 0;  ///< cumulative right wheel angle, positive drives the robot forward [rad]
  double kicker_rad = 0;       ///< upper-body angle about z relative to base_link [rad]
};

/// Why a sample was not queued.
enum class InputStatus {
  kAccepted,
  kNonFinite,   ///< NaN / inf in a fused field, or a stamp outside +-kMaxStampNs
  kStale,       ///< older than the newest sample received by more than input.max_age_s
  kOutOfOrder,  ///< at or before the filter time (already fused past it) or a duplicate stamp
  kTimeJump,    ///< more than input.max_forward_jump_s ahead of the newest sample
};

/// State indices of the EKF: world x, y [m], heading theta [rad], forward speed v [m/s], yaw rate omega
/// [rad/s], gyro z bias [rad/s]. Covariance is in the same order (units squared).
enum StateIndex : int { kX = 0, kY = 1, kTheta = 2, kV = 3, kOmega = 4, kGyroBias = 5, kStateSize = 6 };

using StateVector = Eigen::Matrix<double, kStateSize, 1>;
using StateMatrix = Eigen::Matrix<double, kStateSize, kStateSize>;

/// The fused state at one time, with the transform chain (paper eq. 1-2).
struct NavOutput {
  TimeNs stamp = 0;                                  ///< time of the IMU sample it was fused at [ns]
  StateVector state = StateVector::Zero();           ///< see StateIndex; theta wrapped to (-pi, pi]
  StateMatrix covariance = StateMatrix::Identity();  ///< of state, same order
  double kicker_rad = 0.0;                           ///< kicker joint angle at stamp (last two joint samples)
  geometry::Pose3 T_world_base;                      ///< base_link in world
  geometry::Pose3 T_base_kicker;                     ///< kicker in base_link (rotation about z)
  geometry::Pose3 T_world_camera;                    ///< camera optical frame in world (eq. 1-2)
};

/// Counters and last values, as data (the node copies them into /diagnostics).
struct NavDiagnostics {
  std::uint64_t imu_received = 0;
  std::uint64_t joints_received = 0;
  std::uint64_t imu_fused = 0;     ///< gyro updates accepted by the gate
  std::uint64_t joints_fused = 0;  ///< wheel updates accepted by the gate
  std::uint64_t rejected_non_finite = 0;
  std::uint64_t rejected_stale = 0;
  std::uint64_t rejected_out_of_order = 0;
  std::uint64_t rejected_time_jump = 0;
  std::uint64_t wheel_gated = 0;   ///< wheel samples rejected by the Mahalanobis gate (slip)
  std::uint64_t gyro_gated = 0;    ///< gyro samples rejected by the Mahalanobis gate
  std::uint64_t wheel_forced = 0;  ///< wheel samples fused ungated after too many rejections
  std::uint64_t gyro_forced = 0;
  std::uint64_t joint_gaps = 0;        ///< joint intervals longer than wheels.max_gap_s (re-anchored)
  std::uint64_t wheel_at_rest = 0;     ///< heading holds fused while standing still (wheels.rest_window_s)
  std::uint64_t buffer_overflows = 0;  ///< samples fused early because the buffer was full
  std::uint64_t timeline_resets = 0;   ///< new timelines after repeated time jumps
  double last_wheel_nis = 0.0;         ///< last wheel normalised innovation squared (2 dof)
  double last_gyro_nis = 0.0;          ///< last gyro normalised innovation squared (1 dof)
  double wheel_nis_sum = 0.0;          ///< sum over fused wheel samples (mean should be ~2)
  double gyro_nis_sum = 0.0;           ///< sum over fused gyro samples (mean should be ~1)
};

}  // namespace msl::nav_fuser
