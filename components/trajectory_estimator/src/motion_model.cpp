#include "msl/trajectory_estimator/motion_model.hpp"

#include <algorithm>
#include <cmath>

#include <ceres/jet.h>

#include "motion_impl.hpp"

namespace msl::trajectory_estimator {

MotionModel::MotionModel(MotionModelType type, const PhysicsParams& physics)
    : type_(type), physics_(physics) {}

double MotionModel::drag_constant() const { return detail::MotionConstants::from(type_, physics_).k_drag; }

Vector6d MotionModel::propagate(const Vector6d& x, double dt_s) const {
  Vector6d out;
  detail::propagate(x.data(), dt_s, detail::MotionConstants::from(type_, physics_), out.data());
  return out;
}

Vector6d MotionModel::propagate(const Vector6d& x, double dt_s, Matrix6d* jacobian) const {
  const auto c = detail::MotionConstants::from(type_, physics_);
  Vector6d out;
  if (type_ == MotionModelType::kBallistic) {
    detail::propagate_ballistic(x.data(), dt_s, c.g, out.data());
    if (jacobian != nullptr) {
      jacobian->setIdentity();
      jacobian->topRightCorner<3, 3>() = dt_s * Eigen::Matrix3d::Identity();
    }
    return out;
  }
  using Jet = ceres::Jet<double, 6>;
  Jet xj[6], oj[6];
  for (int i = 0; i < 6; ++i) xj[i] = Jet(x[i], i);
  detail::propagate(xj, dt_s, c, oj);
  for (int i = 0; i < 6; ++i) {
    out[i] = oj[i].a;
    if (jacobian != nullptr) jacobian->row(i) = oj[i].v.transpose();
  }
  return out;
}

MotionModel MotionModel::with_drag_coefficient(double cd) const {
  PhysicsParams p = physics_;
  p.drag_coefficient = cd;
  return MotionModel(type_, p);
}

bool MotionModel::estimates_drag() const {
  return type_ == MotionModelType::kDrag && physics_.estimate_drag_coefficient;
}

Vector6d MotionModel::propagate_flight(const Vector7d& x, double dt_s,
                                       Eigen::Matrix<double, 6, 7>* jacobian) const {
  const auto c = detail::MotionConstants::from(type_, physics_);
  Vector6d out;
  if (type_ != MotionModelType::kDrag) {
    Matrix6d j6;
    out = propagate(Vector6d(x.head<6>()), dt_s, jacobian != nullptr ? &j6 : nullptr);
    if (jacobian != nullptr) {
      jacobian->leftCols<6>() = j6;
      jacobian->col(6).setZero();
    }
    return out;
  }
  using Jet = ceres::Jet<double, 7>;
  Jet xj[7], oj[6];
  for (int i = 0; i < 7; ++i) xj[i] = Jet(x[i], i);
  detail::propagate_cd(xj, dt_s, c, xj[6], oj);
  for (int i = 0; i < 6; ++i) {
    out[i] = oj[i].a;
    if (jacobian != nullptr) jacobian->row(i) = oj[i].v.transpose();
  }
  return out;
}

std::optional<double> MotionModel::time_to_floor(const Vector6d& x, double horizon_s) const {
  const double r = physics_.ball_radius_m;
  if (type_ == MotionModelType::kRolling || !x.allFinite()) return std::nullopt;
  if (type_ == MotionModelType::kBallistic) {
    const double g = physics_.gravity_mps2;
    const double disc = x[5] * x[5] + 2.0 * g * (x[2] - r);
    if (disc < 0.0) return std::nullopt;
    const double t = (x[5] + std::sqrt(disc)) / g;
    if (t < 0.0 || t > horizon_s) return std::nullopt;
    return t;
  }
  // Drag: march with coarse steps, then Newton on z from the bracket's secant point.
  const double step = 0.05;
  double t0 = 0.0;
  Vector6d s0 = x;
  if (s0[2] < r && s0[5] <= 0.0) return 0.0;
  while (t0 < horizon_s) {
    const double t1 = std::min(horizon_s, t0 + step);
    const Vector6d s1 = propagate(s0, t1 - t0);
    if (s1[2] <= r && s1[5] < 0.0 && s0[2] > r) {
      double t = t0 + (t1 - t0) * (s0[2] - r) / (s0[2] - s1[2]);
      for (int i = 0; i < 6; ++i) {
        const Vector6d s = propagate(s0, t - t0);
        if (!(s[5] < -1e-9)) break;
        const double dt = -(s[2] - r) / s[5];
        t = std::clamp(t + dt, t0, t1);
        if (std::abs(dt) < 1e-9) break;
      }
      return t;
    }
    t0 = t1;
    s0 = s1;
  }
  return std::nullopt;
}

Vector6d MotionModel::bounce(const Vector6d& x) const {
  Vector6d out = x;
  out[2] = physics_.ball_radius_m;
  out[3] *= physics_.bounce_tangential_retention;
  out[4] *= physics_.bounce_tangential_retention;
  out[5] = -physics_.restitution * x[5];
  return out;
}

}  // namespace msl::trajectory_estimator
