#include "msl/trajectory_estimator/predictions.hpp"

#include <cmath>
#include <functional>

namespace msl::trajectory_estimator {
namespace {

// Central-difference Jacobian (rows = outputs) of f at x; false if f fails at any perturbed point.
template <int M>
bool numeric_jacobian(const std::function<std::optional<Eigen::Matrix<double, M, 1>>(const Vector6d&)>& f,
                      const Vector6d& x, Eigen::Matrix<double, M, 6>* jac) {
  for (int i = 0; i < 6; ++i) {
    const double h = 1e-5 * std::max(1.0, std::abs(x[i]));
    Vector6d xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    const auto fp = f(xp);
    const auto fm = f(xm);
    if (!fp || !fm) return false;
    jac->col(i) = (*fp - *fm) / (2.0 * h);
  }
  return true;
}

// Time of x(t) = goal_x within [0, t_max], or none.
std::optional<double> time_to_plane_x(const Vector6d& x, const MotionModel& model, double goal_x,
                                      double t_max) {
  if (model.type() == MotionModelType::kBallistic) {
    if (std::abs(x[3]) < 1e-9) return std::nullopt;
    const double t = (goal_x - x[0]) / x[3];
    if (t < 0.0 || t > t_max) return std::nullopt;
    return t;
  }
  const double step = 0.02;
  double t0 = 0.0;
  Vector6d s0 = x;
  double f0 = s0[0] - goal_x;
  if (f0 == 0.0) return 0.0;
  while (t0 < t_max) {
    const double t1 = std::min(t_max, t0 + step);
    const Vector6d s1 = model.propagate(s0, t1 - t0);
    const double f1 = s1[0] - goal_x;
    if ((f0 < 0.0) != (f1 < 0.0)) {
      double lo = t0, hi = t1;
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        const double fm = model.propagate(s0, mid - t0)[0] - goal_x;
        if ((fm < 0.0) == (f0 < 0.0))
          lo = mid;
        else
          hi = mid;
      }
      return 0.5 * (lo + hi);
    }
    t0 = t1;
    s0 = s1;
    f0 = f1;
  }
  return std::nullopt;
}

}  // namespace

std::optional<ImpactPrediction> predict_floor_impact(const StateEstimate& est, const MotionModel& model,
                                                     double horizon_s) {
  if (!est.state.allFinite()) return std::nullopt;
  const auto t_nom = model.time_to_floor(est.state, horizon_s);
  if (!t_nom) return std::nullopt;
  // f(x) = [t, x, y] at contact; a generous horizon for perturbed states keeps the derivative defined.
  const std::function<std::optional<Eigen::Vector3d>(const Vector6d&)> f =
      [&](const Vector6d& x) -> std::optional<Eigen::Vector3d> {
    const auto t = model.time_to_floor(x, horizon_s + 1.0);
    if (!t) return std::nullopt;
    const Vector6d s = model.propagate(x, *t);
    return Eigen::Vector3d(*t, s[0], s[1]);
  };
  ImpactPrediction out;
  out.state = model.propagate(est.state, *t_nom);
  out.stamp = est.stamp + from_seconds(*t_nom);
  out.point = out.state.head<2>();
  Eigen::Matrix<double, 3, 6> j;
  if (numeric_jacobian<3>(f, est.state, &j)) {
    const Eigen::Matrix3d c = j * est.covariance * j.transpose();
    out.covariance = c.bottomRightCorner<2, 2>();
    out.time_sigma_s = std::sqrt(std::max(0.0, c(0, 0)));
  } else {
    out.covariance = est.covariance.topLeftCorner<2, 2>();
  }
  return out;
}

std::optional<GoalCrossing> predict_goal_crossing(const StateEstimate& est, const MotionModel& model,
                                                  double goal_x_m, double goal_half_width_m,
                                                  double goal_height_m, double horizon_s) {
  if (!est.state.allFinite()) return std::nullopt;
  const auto t_floor = model.time_to_floor(est.state, horizon_s);
  const double t_max = t_floor ? *t_floor : horizon_s;
  const auto t_nom = time_to_plane_x(est.state, model, goal_x_m, t_max);
  if (!t_nom) return std::nullopt;
  const std::function<std::optional<Eigen::Vector3d>(const Vector6d&)> f =
      [&](const Vector6d& x) -> std::optional<Eigen::Vector3d> {
    const auto t = time_to_plane_x(x, model, goal_x_m, t_max + 1.0);
    if (!t) return std::nullopt;
    const Vector6d s = model.propagate(x, *t);
    return Eigen::Vector3d(*t, s[1], s[2]);
  };
  const Vector6d s = model.propagate(est.state, *t_nom);
  GoalCrossing out;
  out.stamp = est.stamp + from_seconds(*t_nom);
  out.y_m = s[1];
  out.z_m = s[2];
  out.in_goal = std::abs(s[1]) < goal_half_width_m && s[2] < goal_height_m;
  Eigen::Matrix<double, 3, 6> j;
  if (numeric_jacobian<3>(f, est.state, &j)) {
    const Eigen::Matrix3d c = j * est.covariance * j.transpose();
    out.covariance = c.bottomRightCorner<2, 2>();
    out.time_sigma_s = std::sqrt(std::max(0.0, c(0, 0)));
  } else {
    out.covariance = est.covariance.block<2, 2>(1, 1);
  }
  return out;
}

std::optional<ApexPrediction> predict_apex(const StateEstimate& est, const MotionModel& model,
                                           double horizon_s) {
  if (!est.state.allFinite() || est.state[5] <= 0.0 || model.type() == MotionModelType::kRolling) {
    return std::nullopt;
  }
  const auto apex_time = [&](const Vector6d& x) -> std::optional<double> {
    if (x[5] <= 0.0) return std::nullopt;
    if (model.type() == MotionModelType::kBallistic) return x[5] / model.physics().gravity_mps2;
    double lo = 0.0, hi = 0.0;
    const double step = 0.02;
    while (hi < horizon_s + 1.0) {
      hi += step;
      if (model.propagate(x, hi)[5] <= 0.0) break;
      lo = hi;
    }
    if (model.propagate(x, hi)[5] > 0.0) return std::nullopt;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (model.propagate(x, mid)[5] > 0.0)
        lo = mid;
      else
        hi = mid;
    }
    return 0.5 * (lo + hi);
  };
  const auto t = apex_time(est.state);
  if (!t || *t > horizon_s) return std::nullopt;
  ApexPrediction out;
  const Vector6d s = model.propagate(est.state, *t);
  out.stamp = est.stamp + from_seconds(*t);
  out.point = s.head<3>();
  const std::function<std::optional<Eigen::Matrix<double, 1, 1>>(const Vector6d&)> f =
      [&](const Vector6d& x) -> std::optional<Eigen::Matrix<double, 1, 1>> {
    const auto ta = apex_time(x);
    if (!ta) return std::nullopt;
    Eigen::Matrix<double, 1, 1> h;
    h << model.propagate(x, *ta)[2];
    return h;
  };
  Eigen::Matrix<double, 1, 6> j;
  if (numeric_jacobian<1>(f, est.state, &j)) {
    out.height_sigma_m = std::sqrt(std::max(0.0, (j * est.covariance * j.transpose())(0, 0)));
  }
  return out;
}

}  // namespace msl::trajectory_estimator
