// Rigid poses and the robot -> kicker -> camera chain (paper eq. 1-2).
// Frames: world (field centre, x towards the opponent goal, z up); base_link (wheelbase centre on the floor,
// x forward, z up); kicker (upper body, rotated by the kicker joint about z, origin on the robot vertical
// axis at floor level); camera optical frame (z forward, x right, y down).
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace msl::geometry {

/// Rigid transform T_parent_child: p_parent = rotation * p_child + translation. Translation in metres.
struct Pose3 {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Pose3() = default;
  Pose3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) : rotation(q), translation(t) {}

  /// Maps a point from the child frame to the parent frame.
  Eigen::Vector3d transform(const Eigen::Vector3d& p_child) const { return rotation * p_child + translation; }
  /// Maps a direction (no translation) from the child frame to the parent frame.
  Eigen::Vector3d rotate(const Eigen::Vector3d& d_child) const { return rotation * d_child; }
  /// T_child_parent.
  Pose3 inverse() const;
  /// Composition T_a_c = T_a_b * T_b_c.
  Pose3 operator*(const Pose3& rhs) const;
  /// True if all numbers are finite and the quaternion has unit norm (to 1e-6).
  bool is_valid() const;
};

/// Robot planar pose in world: position of base_link [m] and heading theta [rad] about world z.
struct PlanarPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
};

/// Rotation about z by yaw [rad].
Eigen::Quaterniond yaw_rotation(double yaw_rad);

/// Rotation R_body_optical from the camera optical frame (z forward, x right, y down) to a body frame
/// (x forward, y left, z up) for a camera looking along body x after yawing by yaw_rad and pitching up by
/// pitch_rad.
Eigen::Quaterniond optical_rotation(double yaw_rad, double pitch_rad);

/// T_world_kicker from the robot pose and the kicker joint angle (paper eq. 1: theta_cam = theta_kicker +
/// theta_robot; origin on the robot vertical axis at floor level).
Pose3 kicker_pose_in_world(const PlanarPose& robot, double kicker_angle_rad);

/// T_world_camera = T_world_kicker * T_kicker_camera (paper eq. 2: P_cam = P_robot + R(theta_cam)
/// P_camkicker, extended to the full 3-D camera rotation).
Pose3 camera_pose_in_world(const PlanarPose& robot, double kicker_angle_rad, const Pose3& T_kicker_camera);

/// Interpolation between poses: s = 0 gives a, s = 1 gives b; position linear, rotation slerp on the shortest
/// path. s outside [0, 1] extrapolates with the same constant rates.
Pose3 interpolate(const Pose3& a, const Pose3& b, double s);

/// A pose from a row-major 4x4 (EuRoC T_BS convention, config/robots T_kicker_camera); the rotation is
/// re-orthonormalised.
Pose3 pose_from_row_major(const std::array<double, 16>& m);
/// The row-major 4x4 of a pose (last row 0 0 0 1).
std::array<double, 16> row_major_of(const Pose3& pose);

}  // namespace msl::geometry
