#include "msl/trajectory_estimator/rejection.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "msl/trajectory_estimator/chi_square.hpp"
#include "msl/trajectory_estimator/measurement.hpp"

namespace msl::trajectory_estimator {
namespace {

double rotation_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Eigen::AngleAxisd((a.conjugate() * b).normalized()).angle();
}

// How far p lies beyond the field + margin (or above the height limit) [m]; <= 0 inside.
double beyond_field(const Eigen::Vector3d& p, const TrackerParams& tp) {
  return std::max({std::abs(p.x()) - (0.5 * tp.field_length_m + tp.field_margin_m),
                   std::abs(p.y()) - (0.5 * tp.field_width_m + tp.field_margin_m), p.z() - tp.max_height_m});
}

}  // namespace

const char* to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::kNone:
      return "none";
    case RejectReason::kOutsideField:
      return "outside_field";
    case RejectReason::kStatic:
      return "static";
    case RejectReason::kMovesWithCamera:
      return "moves_with_camera";
    case RejectReason::kNotBallistic:
      return "not_ballistic";
  }
  return "unknown";
}

Rejection reject_unfitted(const std::vector<Measurement>& ms, const geometry::Pose3& camera_now,
                          const geometry::Pose3& camera_at_first, const TrackerParams& tp) {
  Rejection out;
  if (ms.size() < 3) return out;
  Eigen::Vector2d mean_px = Eigen::Vector2d::Zero();
  for (const auto& m : ms) mean_px += m.pixel;
  mean_px /= static_cast<double>(ms.size());
  double spread = 0.0;
  for (const auto& m : ms) spread = std::max(spread, (m.pixel - mean_px).norm());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& m : ms) mean += m.point;
  mean /= static_cast<double>(ms.size());
  // Static in the world: every measurement agrees with the mean back-projected point. With few measurements
  // a flight fit can absorb a static object into a slow, poorly observed velocity.
  const double slack = tp.static_gate_pose_sigma_rad;
  double chi2 = 0.0;
  for (const auto& m : ms) {
    const Eigen::Vector3d y = measurement_residual(m.z, measurement_function(mean, m.camera_position));
    Eigen::Matrix3d s = m.covariance;
    s(1, 1) += slack * slack;
    s(2, 2) += slack * slack;
    chi2 += y.dot(s.ldlt().solve(y));
  }
  const double limit = chi_square_quantile(tp.static_probability, 3.0 * static_cast<double>(ms.size()) - 3.0);
  const bool world_static = chi2 <= limit;
  const bool locked = spread < tp.camera_locked_max_px;
  const bool moved =
      (camera_now.translation - camera_at_first.translation).norm() >= tp.camera_locked_min_motion_m ||
      rotation_angle(camera_now.rotation, camera_at_first.rotation) >= tp.camera_locked_min_turn_rad;
  if (locked && moved) return {RejectReason::kMovesWithCamera, spread, tp.camera_locked_max_px};
  // Static before outside: a still object keeps the world-point gate, which holds while the camera turns.
  if (world_static) return {RejectReason::kStatic, chi2, limit};
  const double beyond = beyond_field(mean, tp);
  if (beyond > 0.0) return {RejectReason::kOutsideField, beyond, 0.0};
  // Still in the image, not still in the world, the camera has not moved enough to tell: wait.
  out.wait = locked;
  return out;
}

Rejection reject_fitted(const StateEstimate& e, double span_s, const MotionModel& model, bool rolling,
                        const TrackerParams& tp, double ball_radius_m) {
  for (const double tau : {0.0, span_s}) {
    const Vector6d x = model.propagate(e.state, tau);
    const double beyond = std::max(beyond_field(x.head<3>(), tp), -0.5 - x[2]);
    if (beyond > 0.0) return {RejectReason::kOutsideField, beyond, 0.0};
  }
  const Eigen::Vector3d v = e.state.tail<3>();
  const Eigen::Matrix3d pv = e.covariance.bottomRightCorner<3, 3>();
  if (v.norm() < tp.min_speed_mps) return {RejectReason::kStatic, v.norm(), tp.min_speed_mps};
  const double significance = v.dot(pv.ldlt().solve(v));
  const double limit = chi_square_quantile(0.99, 3.0);
  if (!(significance > limit)) return {RejectReason::kStatic, significance, limit};
  if (rolling) {
    const double off = std::max(std::abs(e.state[2] - ball_radius_m) - 0.3, std::abs(e.state[5]) - 0.5);
    if (off > 0.0) return {RejectReason::kNotBallistic, off, 0.0};  // constant velocity in the air: no ball
  }
  return {};
}

}  // namespace msl::trajectory_estimator
