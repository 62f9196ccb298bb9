// The EKF math over the planar state (x, y, theta, v, omega, gyro bias); no buffering, no time stamps beyond
// the dt it is given. Unicycle motion with constant v and omega over a step (white acceleration noise), wheel
// odometry as a (v, omega) measurement, gyro z as omega + bias.
#pragma once

#include <Eigen/Core>

#include "msl/nav_fuser/params.hpp"
#include "msl/nav_fuser/types.hpp"

namespace msl::nav_fuser {

/// Result of one gated update.
struct UpdateResult {
  bool accepted = false;  ///< fused (inside the gate, or forced)
  double nis = 0.0;       ///< innovation^T S^-1 innovation
};

/// Copyable EKF state (mean and covariance). Covariance conventions: see StateIndex.
class PlanarEkf {
 public:
  PlanarEkf() = default;
  PlanarEkf(const StateVector& x, const StateMatrix& P) : x_(x), P_(P) {}

  /// Propagates by dt_s >= 0 [s] (midpoint heading integration; covariance by the linearised model plus
  /// process noise: v and omega random walks of PSD accel^2, bias random walk of PSD bias_rw^2).
  void predict(double dt_s, const ProcessParams& process, double gyro_bias_random_walk);

  /// Wheel odometry update, z = (v [m/s], omega [rad/s]) with covariance R. Rejected if the NIS exceeds
  /// gate_chi2 unless force.
  UpdateResult update_wheel(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, double gate_chi2, bool force);

  /// Heading update, z = theta [rad] (the innovation wrapped), variance r [rad^2].
  UpdateResult update_heading(double z, double r, double gate_chi2, bool force);

  /// Gyro z update, z = omega + bias [rad/s], variance r [rad^2/s^2].
  UpdateResult update_gyro(double z, double r, double gate_chi2, bool force);

  const StateVector& x() const { return x_; }
  const StateMatrix& P() const { return P_; }

 private:
  template <int M>
  UpdateResult update(const Eigen::Matrix<double, M, 1>& innovation,
                      const Eigen::Matrix<double, M, kStateSize>& H, const Eigen::Matrix<double, M, M>& R,
                      double gate_chi2, bool force);
  StateVector x_ = StateVector::Zero();
  StateMatrix P_ = StateMatrix::Identity();
};

/// Angle wrapped to (-pi, pi] [rad].
double wrap_angle(double a);

}  // namespace msl::nav_fuser
