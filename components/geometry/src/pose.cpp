#include "msl/geometry/pose.hpp"

#include <cmath>

namespace msl::geometry {

Pose3 Pose3::inverse() const {
  const Eigen::Quaterniond qi = rotation.conjugate();
  return Pose3(qi, -(qi * translation));
}

Pose3 Pose3::operator*(const Pose3& rhs) const {
  return Pose3((rotation * rhs.rotation).normalized(), rotation * rhs.translation + translation);
}

bool Pose3::is_valid() const {
  return rotation.coeffs().allFinite() && translation.allFinite() && std::abs(rotation.norm() - 1.0) < 1e-6;
}

Eigen::Quaterniond yaw_rotation(double yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
}

Eigen::Quaterniond optical_rotation(double yaw_rad, double pitch_rad) {
  // Columns: optical x (right) = body -y, optical y (down) = body -z, optical z (forward) = body x.
  Eigen::Matrix3d r_body_optical;
  r_body_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  // Pitch up = rotation about body y by -pitch (moves x towards +z).
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                            Eigen::AngleAxisd(-pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                            r_body_optical;
  return Eigen::Quaterniond(r).normalized();
}

Pose3 kicker_pose_in_world(const PlanarPose& robot, double kicker_angle_rad) {
  return Pose3(yaw_rotation(robot.theta_rad + kicker_angle_rad), Eigen::Vector3d(robot.x_m, robot.y_m, 0.0));
}

Pose3 camera_pose_in_world(const PlanarPose& robot, double kicker_angle_rad, const Pose3& T_kicker_camera) {
  return kicker_pose_in_world(robot, kicker_angle_rad) * T_kicker_camera;
}

Pose3 interpolate(const Pose3& a, const Pose3& b, double s) {
  const Eigen::Vector3d t = a.translation + s * (b.translation - a.translation);
  Eigen::Quaterniond delta = a.rotation.conjugate() * b.rotation;
  if (delta.w() < 0.0) delta.coeffs() *= -1.0;  // shortest path
  const Eigen::AngleAxisd aa(delta.normalized());
  const Eigen::Quaterniond q = a.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(s * aa.angle(), aa.axis()));
  return Pose3(q.normalized(), t);
}

Pose3 pose_from_row_major(const std::array<double, 16>& m) {
  Eigen::Matrix3d r;
  r << m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10];
  return Pose3(Eigen::Quaterniond(r).normalized(), Eigen::Vector3d(m[3], m[7], m[11]));
}

std::array<double, 16> row_major_of(const Pose3& pose) {
  const Eigen::Matrix3d r = pose.rotation.toRotationMatrix();
  std::array<double, 16> m{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[static_cast<std::size_t>(i * 4 + j)] = r(i, j);
    m[static_cast<std::size_t>(i * 4 + 3)] = pose.translation(i);
  }
  m[15] = 1.0;
  return m;
}

}  // namespace msl::geometry
