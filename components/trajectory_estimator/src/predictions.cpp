// Predictions from a state estimate. An event time t*(x) is where a component of the propagated state reaches
// a value (floor: z = radius; goal line: x = goal_x; apex: vz = 0); its derivative follows from the implicit
// function theorem through the transition Jacobian Phi = d x(t*) / d x0, one propagation instead of a
// perturbed root search per state component: dt*/dx0 = -Phi_i / xdot_i(t*), d x_j(t*)/dx0 = Phi_j + xdot_j
// dt*/dx0.
#include "msl/trajectory_estimator/predictions.hpp"

#include <cmath>

namespace msl::trajectory_estimator {
namespace {

// d(state)/dt of the model at x (drag from a short central difference; exact for ballistic).
Vector6d state_rate(const MotionModel& model, const Vector6d& x) {
  if (model.type() == MotionModelType::kBallistic) {
    Vector6d d;
    d << x[3], x[4], x[5], 0.0, 0.0, -model.physics().gravity_mps2;
    return d;
  }
  const double h = 1e-4;
  return (model.propagate(x, h) - model.propagate(x, -h)) / (2.0 * h);
}

// Time within [0, t_max] at which component i of the propagated state reaches value (crossing in the
// direction given by the sign of the first difference), found by marching then Newton; none if it does not.
std::optional<double> time_to_value(const Vector6d& x, const MotionModel& model, int i, double value,
                                    double t_max) {
  const double step = 0.05;
  double t0 = 0.0;
  Vector6d s0 = x;
  double f0 = s0[i] - value;
  if (f0 == 0.0) return 0.0;
  while (t0 < t_max) {
    const double t1 = std::min(t_max, t0 + step);
    const Vector6d s1 = model.propagate(s0, t1 - t0);
    const double f1 = s1[i] - value;
    if ((f0 < 0.0) != (f1 < 0.0)) {
      // Newton from the bracket's secant point, kept inside the bracket.
      double t = t0 + (t1 - t0) * f0 / (f0 - f1);
      for (int k = 0; k < 6; ++k) {
        const Vector6d s = model.propagate(s0, t - t0);
        const double rate = state_rate(model, s)[i];
        if (!(std::abs(rate) > 1e-12)) break;
        const double dt = -(s[i] - value) / rate;
        t = std::clamp(t + dt, t0, t1);
        if (std::abs(dt) < 1e-9) break;
      }
      return t;
    }
    t0 = t1;
    s0 = s1;
    f0 = f1;
  }
  return std::nullopt;
}

struct Event {
  double t = 0.0;
  Vector6d state = Vector6d::Zero();
  Eigen::Matrix<double, 7, 6> jacobian;  // rows: t*, then the 6 state components at t*
};

// The event at time t of component i: state and the Jacobian of (t*, x(t*)) with respect to the initial
// state.
std::optional<Event> event_at(const Vector6d& x, const MotionModel& model, int i, double t) {
  Event e;
  e.t = t;
  Matrix6d phi;
  e.state = model.propagate(x, t, &phi);
  const Vector6d rate = state_rate(model, e.state);
  if (!(std::abs(rate[i]) > 1e-9)) return std::nullopt;
  const Eigen::Matrix<double, 1, 6> dt = -phi.row(i) / rate[i];
  e.jacobian.row(0) = dt;
  e.jacobian.bottomRows<6>() = phi + rate * dt;
  return e;
}

}  // namespace

std::optional<ImpactPrediction> predict_floor_impact(const StateEstimate& est, const MotionModel& model,
                                                     double horizon_s) {
  if (!est.state.allFinite()) return std::nullopt;
  const auto t_nom = model.time_to_floor(est.state, horizon_s);
  if (!t_nom) return std::nullopt;
  ImpactPrediction out;
  out.stamp = est.stamp + from_seconds(*t_nom);
  const auto e = event_at(est.state, model, 2, *t_nom);
  out.state = e ? e->state : model.propagate(est.state, *t_nom);
  out.point = out.state.head<2>();
  if (e) {
    Eigen::Matrix<double, 3, 6> j;
    j << e->jacobian.row(0), e->jacobian.row(1), e->jacobian.row(2);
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
                                                  double goal_height_m, double horizon_s,
                                                  const std::optional<std::optional<double>>& floor_time_s) {
  if (!est.state.allFinite()) return std::nullopt;
  const std::optional<double> t_floor =
      floor_time_s ? *floor_time_s : model.time_to_floor(est.state, horizon_s);
  const double t_max = t_floor ? *t_floor : horizon_s;
  std::optional<double> t_nom;
  if (model.type() == MotionModelType::kBallistic) {
    if (std::abs(est.state[3]) < 1e-9) return std::nullopt;
    const double t = (goal_x_m - est.state[0]) / est.state[3];
    if (t >= 0.0 && t <= t_max) t_nom = t;
  } else {
    t_nom = time_to_value(est.state, model, 0, goal_x_m, t_max);
  }
  if (!t_nom) return std::nullopt;
  const auto e = event_at(est.state, model, 0, *t_nom);
  const Vector6d s = e ? e->state : model.propagate(est.state, *t_nom);
  GoalCrossing out;
  out.stamp = est.stamp + from_seconds(*t_nom);
  out.y_m = s[1];
  out.z_m = s[2];
  out.in_goal = std::abs(s[1]) < goal_half_width_m && s[2] < goal_height_m;
  if (e) {
    Eigen::Matrix<double, 3, 6> j;
    j << e->jacobian.row(0), e->jacobian.row(2), e->jacobian.row(3);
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
  const std::optional<double> t = model.type() == MotionModelType::kBallistic
                                      ? std::optional<double>(est.state[5] / model.physics().gravity_mps2)
                                      : time_to_value(est.state, model, 5, 0.0, horizon_s);
  if (!t || *t > horizon_s) return std::nullopt;
  const auto e = event_at(est.state, model, 5, *t);
  ApexPrediction out;
  const Vector6d s = e ? e->state : model.propagate(est.state, *t);
  out.stamp = est.stamp + from_seconds(*t);
  out.point = s.head<3>();
  if (e) {
    const Eigen::Matrix<double, 1, 6> j = e->jacobian.row(3);  // z at the apex
    out.height_sigma_m = std::sqrt(std::max(0.0, (j * est.covariance * j.transpose())(0, 0)));
  }
  return out;
}

}  // namespace msl::trajectory_estimator
