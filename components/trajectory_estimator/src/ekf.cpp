// Paper section 3.5 (initial-state EKF) and the current-state variant.
#include "msl/trajectory_estimator/ekf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "msl/trajectory_estimator/chi_square.hpp"
#include "msl/trajectory_estimator/measurement.hpp"

namespace msl::trajectory_estimator {

TrajectoryEkf::TrajectoryEkf(const EkfParams& params, const MotionModel& model)
    : params_(params), model_(model), gate_(chi_square_quantile(params.gate_probability, 3.0)) {}

void TrajectoryEkf::initialize(const StateEstimate& at_ref, TimeNs last_measurement_stamp) {
  initialized_ = true;
  if (params_.variant == EkfVariant::kInitialState) {
    state_ = at_ref;
  } else {
    Matrix6d f;
    state_.state = model_.propagate(at_ref.state, to_seconds(last_measurement_stamp - at_ref.stamp), &f);
    state_.covariance = f * at_ref.covariance * f.transpose();
    state_.stamp = last_measurement_stamp;
  }
  last_stamp_ = last_measurement_stamp;
}

Matrix6d TrajectoryEkf::process_noise(double dt) const {
  Matrix6d q = Matrix6d::Zero();
  if (params_.variant == EkfVariant::kInitialState) {
    q.diagonal() << Eigen::Vector3d::Constant(params_.q_position_m2ps * dt),
        Eigen::Vector3d::Constant(params_.q_velocity_m2ps3 * dt);
  } else {
    const double a = params_.q_acceleration_m2ps3;
    const Eigen::Matrix3d i3 = Eigen::Matrix3d::Identity();
    q.topLeftCorner<3, 3>() = a * dt * dt * dt / 3.0 * i3;
    q.topRightCorner<3, 3>() = a * dt * dt / 2.0 * i3;
    q.bottomLeftCorner<3, 3>() = a * dt * dt / 2.0 * i3;
    q.bottomRightCorner<3, 3>() = a * dt * i3;
  }
  return q;
}

void TrajectoryEkf::predict(TimeNs t) {
  if (!initialized_ || t <= last_stamp_) return;
  const double dt = to_seconds(t - last_stamp_);
  if (params_.variant == EkfVariant::kInitialState) {
    state_.covariance += process_noise(dt);  // X_k|k-1 = X_k-1, P += Q dt
  } else {
    Matrix6d f;
    state_.state = model_.propagate(state_.state, dt, &f);
    state_.covariance = f * state_.covariance * f.transpose() + process_noise(dt);
    state_.stamp = t;
  }
  last_stamp_ = t;
}

PredictedMeasurement TrajectoryEkf::predict_measurement(TimeNs t, const Eigen::Vector3d& camera_world) const {
  const StateEstimate e = estimate_at(t);
  const Eigen::Matrix3d hp = measurement_jacobian(e.state.head<3>(), camera_world);
  PredictedMeasurement out;
  out.z = measurement_function(e.state.head<3>(), camera_world);
  out.covariance = hp * e.covariance.topLeftCorner<3, 3>() * hp.transpose();
  return out;
}

EkfUpdateResult TrajectoryEkf::update(const Measurement& m) {
  EkfUpdateResult out;
  if (!initialized_) return out;
  predict(m.stamp);
  Matrix6d f = Matrix6d::Identity();
  Vector6d x_now = state_.state;
  if (params_.variant == EkfVariant::kInitialState) {
    x_now = model_.propagate(state_.state, to_seconds(m.stamp - state_.stamp), &f);
  }
  const Eigen::Vector3d p = x_now.head<3>();
  // H = dh/dp * d(p_k)/dX (position rows of the transition; [I, t I] for the ballistic model).
  Eigen::Matrix<double, 3, 6> h = measurement_jacobian(p, m.camera_position) * f.topRows<3>();
  const Eigen::Vector3d hz = measurement_function(p, m.camera_position);
  out.innovation = measurement_residual(m.z, hz);
  // Distance row in inverse-distance space (as in the ML residual): y0 = (z0 - h0) z0 / h0, H0 *= (z0 /
  // h0)^2.
  const double ratio = m.z.x() / hz.x();
  out.innovation.x() *= ratio;
  h.row(0) *= ratio * ratio;
  const Eigen::Matrix<double, 6, 3> pht = state_.covariance * h.transpose();
  out.innovation_covariance = h * pht + m.covariance;
  const Eigen::LDLT<Eigen::Matrix3d> s_ldlt(out.innovation_covariance);
  out.nis = out.innovation.dot(s_ldlt.solve(out.innovation));
  if (!std::isfinite(out.nis) || out.nis > gate_) return out;
  const Eigen::Matrix<double, 6, 3> k = s_ldlt.solve(pht.transpose()).transpose();
  state_.state += k * out.innovation;
  const Matrix6d ikh = Matrix6d::Identity() - k * h;
  state_.covariance = ikh * state_.covariance * ikh.transpose() + k * m.covariance * k.transpose();
  state_.covariance = 0.5 * (state_.covariance + state_.covariance.transpose());
  out.applied = true;
  return out;
}

StateEstimate TrajectoryEkf::estimate_at(TimeNs t) const {
  StateEstimate out;
  out.stamp = t;
  Matrix6d f;
  out.state = model_.propagate(state_.state, to_seconds(t - state_.stamp), &f);
  out.covariance = f * state_.covariance * f.transpose();
  if (params_.variant == EkfVariant::kCurrentState && t > state_.stamp) {
    out.covariance += process_noise(to_seconds(t - state_.stamp));
  }
  return out;
}

}  // namespace msl::trajectory_estimator
