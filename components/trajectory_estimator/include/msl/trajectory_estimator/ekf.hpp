// Extended Kalman filter of a flight segment (paper section 3.5), initialised from the ML fit.
// kInitialState (paper): state = [p; v] at t_ref; predict X = X, P += Q dt; h(X, k) = h(f(X, t_k - t_ref)).
// kCurrentState: state = [p; v] at the last update, propagated by the motion model, with white acceleration
// noise Q = q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I]. Update: innovation z - h (the paper's "+" is a slip),
// S = H P H^T + R, Joseph-form covariance update, chi-square(3) gate on the NIS. The distance component is
// compared in inverse-distance space (y0 = (z0 - h0) z0 / h0), like the ML residual, because the apparent
// radius (~ 1/d) is what carries Gaussian noise. With a drag model that estimates Cd the state has a 7th
// component, the drag coefficient (random walk q_drag_coefficient_1ps); otherwise it is fixed (zero
// variance). Measurements that share a flight-constant camera pose error (a robot of a team, pose_bias.hpp)
// update it as a Schmidt-Kalman filter: the error is a consider parameter, its cross-covariance with the
// state enters the gain and the innovation covariance, and the published covariance is P + S Sigma S^T.
#pragma once

#include "msl/trajectory_estimator/motion_model.hpp"
#include "msl/trajectory_estimator/params.hpp"
#include "msl/trajectory_estimator/pose_bias.hpp"
#include "msl/trajectory_estimator/types.hpp"

namespace msl::trajectory_estimator {

/// Outcome of one EKF update.
struct EkfUpdateResult {
  bool applied = false;  ///< false if gated out (state unchanged except predict)
  double nis = 0.0;      ///< y^T S^-1 y
  Eigen::Vector3d innovation = Eigen::Vector3d::Zero();  ///< z - h, azimuth wrapped [m, rad, rad]
  Eigen::Matrix3d innovation_covariance = Eigen::Matrix3d::Identity();  ///< S
};

/// Predicted measurement of a filter at a time: h and S (without R) for association.
struct PredictedMeasurement {
  Eigen::Vector3d z = Eigen::Vector3d::Zero();           ///< h [m, rad, rad]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< H P H^T (add R_k for S)
};

/// EKF of one flight segment; copyable.
class TrajectoryEkf {
 public:
  TrajectoryEkf(const EkfParams& params, const MotionModel& model);

  /// Seeds the filter with a state at t_ref (e.g. the ML fit) and the time of the last measurement it used;
  /// pose_bias: the seed's pose-error terms (its covariance includes them).
  void initialize(const FlightEstimate& at_ref, TimeNs last_measurement_stamp,
                  const PoseBiasTerms& pose_bias = {});
  /// Same with the model's drag coefficient, known (zero variance).
  void initialize(const StateEstimate& at_ref, TimeNs last_measurement_stamp);
  bool initialized() const { return initialized_; }

  /// Process noise up to t (no-op for t <= last time).
  void predict(TimeNs t);
  /// predict(m.stamp), then the update with gate; returns the NIS.
  EkfUpdateResult update(const Measurement& m);
  /// Predicted measurement and H P H^T at time t seen from camera_world (no state change).
  PredictedMeasurement predict_measurement(TimeNs t, const Eigen::Vector3d& camera_world) const;

  /// State and covariance of the ball at time t (propagated through the motion model; for the current-state
  /// variant process noise is added for t after the last update).
  StateEstimate estimate_at(TimeNs t) const;
  /// Internal state: at t_ref (initial-state variant) or at the last update (current-state variant).
  StateEstimate state() const { return flight_state().kinematic(); }
  /// The same with the drag coefficient (covariance with the pose-error terms).
  FlightEstimate flight_state() const;
  /// Pose-error terms at time t (S propagated like the state).
  PoseBiasTerms pose_bias_at(TimeNs t) const;
  /// Current drag coefficient estimate and its 1-sigma (0 when fixed).
  double drag_coefficient() const { return state_.drag_coefficient(); }
  double drag_coefficient_sigma() const { return flight_state().drag_coefficient_sigma(); }
  TimeNs last_stamp() const { return last_stamp_; }
  const EkfParams& params() const { return params_; }
  const MotionModel& model() const { return model_; }

 private:
  Matrix7d process_noise(double dt) const;
  /// Ball state at t from the internal state and d(state)/d(internal state).
  Vector6d state_at(TimeNs t, Eigen::Matrix<double, 6, 7>* jacobian) const;

  EkfParams params_;
  MotionModel model_;
  double gate_ = 0.0;
  bool initialized_ = false;
  bool estimate_cd_ = false;
  FlightEstimate state_;  // covariance: the noise part (without pose_bias_)
  PoseBiasTerms pose_bias_;
  TimeNs last_stamp_ = 0;
};

}  // namespace msl::trajectory_estimator
