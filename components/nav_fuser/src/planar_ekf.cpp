#include "msl/nav_fuser/planar_ekf.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace msl::nav_fuser {

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

void PlanarEkf::predict(double dt, const ProcessParams& process, double gyro_bias_random_walk) {
  if (!(dt > 0.0)) return;
  const double v = x_(kV);
  const double w = x_(kOmega);
  const double th_mid = x_(kTheta) + 0.5 * w * dt;
  const double c = std::cos(th_mid);
  const double s = std::sin(th_mid);
  x_(kX) += v * c * dt;
  x_(kY) += v * s * dt;
  x_(kTheta) = wrap_angle(x_(kTheta) + w * dt);

  // F = d f / d x; only the non-identity entries (P' = F P F^T exploited through block updates would be
  // faster but the 6x6 product is cheap enough: see bench_nav_fuser).
  StateMatrix F = StateMatrix::Identity();
  F(kX, kTheta) = -v * s * dt;
  F(kX, kV) = c * dt;
  F(kX, kOmega) = -0.5 * v * s * dt * dt;
  F(kY, kTheta) = v * c * dt;
  F(kY, kV) = s * dt;
  F(kY, kOmega) = 0.5 * v * c * dt * dt;
  F(kTheta, kOmega) = dt;
  P_ = F * P_ * F.transpose();

  // Discrete white-acceleration noise: for the (theta, omega) pair [dt^3/3, dt^2/2; dt^2/2, dt] q; v only dt
  // q (its effect on position enters through F at the next steps).
  const double qa = process.accel_sigma_mps2 * process.accel_sigma_mps2;
  const double qw = process.yaw_accel_sigma_radps2 * process.yaw_accel_sigma_radps2;
  const double qb = gyro_bias_random_walk * gyro_bias_random_walk;
  P_(kV, kV) += qa * dt;
  P_(kTheta, kTheta) += qw * dt * dt * dt / 3.0;
  P_(kTheta, kOmega) += qw * dt * dt / 2.0;
  P_(kOmega, kTheta) += qw * dt * dt / 2.0;
  P_(kOmega, kOmega) += qw * dt;
  P_(kGyroBias, kGyroBias) += qb * dt;
}

template <int M>
UpdateResult PlanarEkf::update(const Eigen::Matrix<double, M, 1>& y,
                               const Eigen::Matrix<double, M, kStateSize>& H,
                               const Eigen::Matrix<double, M, M>& R, double gate_chi2, bool force) {
  UpdateResult result;
  const Eigen::Matrix<double, kStateSize, M> PHt = P_ * H.transpose();
  const Eigen::Matrix<double, M, M> S = H * PHt + R;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  if (llt.info() != Eigen::Success) return result;
  result.nis = y.dot(llt.solve(y));
  if (!std::isfinite(result.nis)) return result;
  if (result.nis > gate_chi2 && !force) return result;
  const Eigen::Matrix<double, kStateSize, M> K = llt.solve(PHt.transpose()).transpose();
  x_ += K * y;
  x_(kTheta) = wrap_angle(x_(kTheta));
  // Joseph form keeps P symmetric positive definite with forced (large-innovation) updates too.
  const StateMatrix IKH = StateMatrix::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  result.accepted = true;
  return result;
}

UpdateResult PlanarEkf::update_wheel(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, double gate_chi2,
                                     bool force) {
  Eigen::Matrix<double, 2, kStateSize> H = Eigen::Matrix<double, 2, kStateSize>::Zero();
  H(0, kV) = 1.0;
  H(1, kOmega) = 1.0;
  const Eigen::Vector2d y(z(0) - x_(kV), z(1) - x_(kOmega));
  return update<2>(y, H, R, gate_chi2, force);
}

UpdateResult PlanarEkf::update_heading(double z, double r, double gate_chi2, bool force) {
  Eigen::Matrix<double, 1, kStateSize> H = Eigen::Matrix<double, 1, kStateSize>::Zero();
  H(0, kTheta) = 1.0;
  const Eigen::Matrix<double, 1, 1> y(wrap_angle(z - x_(kTheta)));
  const Eigen::Matrix<double, 1, 1> R(r);
  return update<1>(y, H, R, gate_chi2, force);
}

UpdateResult PlanarEkf::update_gyro(double z, double r, double gate_chi2, bool force) {
  Eigen::Matrix<double, 1, kStateSize> H = Eigen::Matrix<double, 1, kStateSize>::Zero();
  H(0, kOmega) = 1.0;
  H(0, kGyroBias) = 1.0;
  const Eigen::Matrix<double, 1, 1> y(z - x_(kOmega) - x_(kGyroBias));
  const Eigen::Matrix<double, 1, 1> R(r);
  return update<1>(y, H, R, gate_chi2, force);
}

}  // namespace msl::nav_fuser
