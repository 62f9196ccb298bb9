// Paper section 3.5 (initial-state EKF) and the current-state variant, with the drag coefficient as an
// optional 7th state.
#include "msl/trajectory_estimator/ekf.hpp"

#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "msl/trajectory_estimator/association.hpp"
#include "msl/trajectory_estimator/chi_square.hpp"
#include "msl/trajectory_estimator/measurement.hpp"

namespace msl::trajectory_estimator {

TrajectoryEkf::TrajectoryEkf(const EkfParams& params, const MotionModel& model)
    : params_(params),
      model_(model),
      gate_(chi_square_quantile(params.gate_probability, 3.0)),
      estimate_cd_(model.estimates_drag()) {}

void TrajectoryEkf::initialize(const StateEstimate& at_ref, TimeNs last_measurement_stamp) {
  FlightEstimate f;
  f.stamp = at_ref.stamp;
  f.state << at_ref.state, (model_.type() == MotionModelType::kDrag ? model_.drag_coefficient() : 0.0);
  f.covariance.setZero();
  f.covariance.topLeftCorner<6, 6>() = at_ref.covariance;
  initialize(f, last_measurement_stamp);
}

void TrajectoryEkf::initialize(const FlightEstimate& at_ref, TimeNs last_measurement_stamp,
                               const PoseBiasTerms& pose_bias) {
  initialized_ = true;
  FlightEstimate f = at_ref;
  pose_bias_ = pose_bias;
  if (!pose_bias_.empty()) {
    f.covariance -= pose_bias_.covariance();
    f.covariance = 0.5 * (f.covariance + f.covariance.transpose());
  }
  if (!estimate_cd_) {  // a fixed coefficient: the model's, no variance, no correlation
    f.state[6] = model_.type() == MotionModelType::kDrag ? model_.drag_coefficient() : 0.0;
    f.covariance.row(6).setZero();
    f.covariance.col(6).setZero();
    Matrix7d no_cd = Matrix7d::Identity();
    no_cd(6, 6) = 0.0;
    pose_bias_.premultiply(no_cd);
  }
  if (params_.variant == EkfVariant::kInitialState) {
    state_ = f;
  } else {
    Eigen::Matrix<double, 6, 7> j;
    const Vector6d x = model_.propagate_flight(f.state, to_seconds(last_measurement_stamp - f.stamp), &j);
    Matrix7d full = Matrix7d::Identity();
    full.topRows<6>() = j;
    state_.state << x, f.state[6];
    state_.covariance = full * f.covariance * full.transpose();
    state_.stamp = last_measurement_stamp;
    pose_bias_.premultiply(full);
  }
  last_stamp_ = last_measurement_stamp;
}

FlightEstimate TrajectoryEkf::flight_state() const {
  FlightEstimate f = state_;
  if (!pose_bias_.empty()) f.covariance += pose_bias_.covariance();
  return f;
}

PoseBiasTerms TrajectoryEkf::pose_bias_at(TimeNs t) const {
  PoseBiasTerms out = pose_bias_;
  Eigen::Matrix<double, 6, 7> f;
  state_at(t, &f);
  Matrix7d full = Matrix7d::Identity();
  full.topRows<6>() = f;
  out.premultiply(full);
  return out;
}

Matrix7d TrajectoryEkf::process_noise(double dt) const {
  Matrix7d q = Matrix7d::Zero();
  if (params_.variant == EkfVariant::kInitialState) {
    q.diagonal().head<6>() << Eigen::Vector3d::Constant(params_.q_position_m2ps * dt),
        Eigen::Vector3d::Constant(params_.q_velocity_m2ps3 * dt);
  } else {
    const double a = params_.q_acceleration_m2ps3;
    const Eigen::Matrix3d i3 = Eigen::Matrix3d::Identity();
    q.topLeftCorner<3, 3>() = a * dt * dt * dt / 3.0 * i3;
    q.block<3, 3>(0, 3) = a * dt * dt / 2.0 * i3;
    q.block<3, 3>(3, 0) = a * dt * dt / 2.0 * i3;
    q.block<3, 3>(3, 3) = a * dt * i3;
  }
  if (estimate_cd_) q(6, 6) = params_.q_drag_coefficient_1ps * dt;
  return q;
}

void TrajectoryEkf::predict(TimeNs t) {
  if (!initialized_ || t <= last_stamp_) return;
  const double dt = to_seconds(t - last_stamp_);
  if (params_.variant == EkfVariant::kInitialState) {
    state_.covariance += process_noise(dt);  // X_k|k-1 = X_k-1, P += Q dt
  } else {
    Eigen::Matrix<double, 6, 7> j;
    const Vector6d x = model_.propagate_flight(state_.state, dt, &j);
    Matrix7d f = Matrix7d::Identity();
    f.topRows<6>() = j;
    state_.state.head<6>() = x;
    state_.covariance = f * state_.covariance * f.transpose() + process_noise(dt);
    state_.stamp = t;
    pose_bias_.premultiply(f);
  }
  last_stamp_ = t;
}

Vector6d TrajectoryEkf::state_at(TimeNs t, Eigen::Matrix<double, 6, 7>* jacobian) const {
  return model_.propagate_flight(state_.state, to_seconds(t - state_.stamp), jacobian);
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
  Eigen::Matrix<double, 6, 7> f;
  const Vector6d x_now = state_at(m.stamp, &f);
  const Eigen::Vector3d p = x_now.head<3>();
  // Schmidt-Kalman: z = h(p - c + b_xy) + [0, 0, b_yaw] + n with the robot's pose error b estimated b^ by
  // the fit (0 for a robot it did not see) and left there: the error b - b^ (covariance Sigma_r, C =
  // cov(e, b_r)) is a consider parameter. Its D Sigma D^T leaves R_k for the terms with the state's error:
  // S_in = H P H^T - H C D^T - D C^T H^T + D Sigma D^T + R_n, K = (P H^T - C D^T) S_in^-1.
  const bool shares_pose_error = m.pose_source >= 0;
  Eigen::Vector3d camera = m.camera_position;
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  Eigen::Matrix3d bias_covariance = m.pose_bias_covariance;
  if (shares_pose_error && pose_bias_.has(m.pose_source)) {
    bias = pose_bias_.estimate(m.pose_source);
    bias_covariance = pose_bias_.source_covariance(m.pose_source);
    camera.head<2>() -= bias.head<2>();
  }
  // H = dh/dp * d(p_k)/dX (position rows of the transition; [I, t I, 0] for the ballistic model).
  Eigen::Matrix<double, 3, 7> h = measurement_jacobian(p, camera) * f.topRows<3>();
  Eigen::Vector3d hz = measurement_function(p, camera);
  hz.z() = wrap_angle(hz.z() + bias.z());
  Eigen::Matrix3d r = m.covariance + stamp_covariance(p, x_now.tail<3>(), camera, m.stamp_sigma_s);
  Eigen::Matrix3d d = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 7, 3> cross = Eigen::Matrix<double, 7, 3>::Zero();
  if (shares_pose_error) {
    r -= m.pose_bias_z_covariance;
    d = pose_bias_jacobian(p, camera);
    cross = pose_bias_.cross_covariance(m.pose_source);
  }
  const Matrix7d p_total = pose_bias_.empty() ? state_.covariance : flight_state().covariance;
  Eigen::Matrix3d predicted = h * p_total * h.transpose();
  if (shares_pose_error) {
    const Eigen::Matrix3d hcd = h * cross * d.transpose();
    predicted += d * bias_covariance * d.transpose() - hcd - hcd.transpose();
  }
  const Innovation in = innovation(m.z, r, hz, predicted);
  out.innovation = in.y;
  out.innovation_covariance = in.s;
  out.nis = in.nis;
  h.row(0) *= in.distance_row_scale;
  d.row(0) *= in.distance_row_scale;
  const Eigen::Matrix<double, 7, 3> pht = p_total * h.transpose() - cross * d.transpose();
  const Eigen::LDLT<Eigen::Matrix3d> s_ldlt(in.s);
  if (!std::isfinite(out.nis) || out.nis > gate_) return out;
  const Eigen::Matrix<double, 7, 3> k = s_ldlt.solve(pht.transpose()).transpose();
  state_.state += k * out.innovation;
  if (estimate_cd_) {
    const PhysicsParams& ph = model_.physics();
    state_.state[6] = std::clamp(state_.state[6], ph.drag_coefficient_min, ph.drag_coefficient_max);
  }
  // Joseph form (right for any gain) on the noise part; the pose errors' part through S.
  const Matrix7d ikh = Matrix7d::Identity() - k * h;
  state_.covariance = ikh * state_.covariance * ikh.transpose() + k * r * k.transpose();
  state_.covariance = 0.5 * (state_.covariance + state_.covariance.transpose());
  pose_bias_.premultiply(ikh);
  if (shares_pose_error) pose_bias_.add(m.pose_source, m.pose_bias_covariance, k * d);
  out.applied = true;
  return out;
}

StateEstimate TrajectoryEkf::estimate_at(TimeNs t) const {
  StateEstimate out;
  out.stamp = t;
  Eigen::Matrix<double, 6, 7> f;
  out.state = state_at(t, &f);
  Matrix7d p = pose_bias_.empty() ? state_.covariance : flight_state().covariance;
  if (params_.variant == EkfVariant::kCurrentState && t > state_.stamp)
    p += process_noise(to_seconds(t - state_.stamp));
  out.covariance = f * p * f.transpose();
  return out;
}

}  // namespace msl::trajectory_estimator
