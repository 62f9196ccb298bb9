// Camera pose errors that stay constant over a flight: a robot's self-localisation is off by a few cm and a
// few tenths of a degree for seconds, so its measurements share one error instead of independent ones.
// Treating it as white noise per frame would weight the bearings as if frame-to-frame differences were that
// noisy (they are not: the error cancels in them) and would average it away over frames (it does not
// average). Instead the ML fit estimates each robot's error with its prior (a 3-parameter block per robot),
// and the EKF carries it on as a consider parameter of a Schmidt-Kalman filter: the fit's estimate b^ and
// covariance Sigma are kept, the filter's error e = e_n + S (b - b^), and the published covariance is
// P + S Sigma S^T. Error b = [x, y, yaw] of the camera pose the robot believes, minus the true one
// [m, m, rad]; the measurement of a ball at p is h(p - c + b_xy) + [0, 0, b_yaw] with c the believed camera.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "msl/trajectory_estimator/types.hpp"

namespace msl::trajectory_estimator {

/// The flight-constant pose error of a frame's camera: which robot (source >= 0; -1 = none) and its prior
/// covariance over [x, y, yaw] [m^2, m^2, rad^2].
struct PoseBias {
  int source = -1;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  bool active() const { return source >= 0 && covariance.allFinite() && covariance.trace() > 0.0; }
};

/// dz/db of a ball at p_world seen from camera_world (the camera position corrected by b^ already): the
/// position columns are dh/dp (a camera error moves the ball the other way), yaw moves the azimuth. The
/// camera's lever arm about the robot centre is ignored (2 mm for 0.5 deg at 0.2 m).
Eigen::Matrix3d pose_bias_jacobian(const Eigen::Vector3d& p_world, const Eigen::Vector3d& camera_world);

/// The sources' pose errors as a flight estimate carries them: estimate b^ and covariance Sigma (3 per
/// source, correlated across sources once a fit has seen several), and the sensitivity S (7 x 3 per source)
/// of the estimate's error to b - b^.
class PoseBiasTerms {
 public:
  bool empty() const { return sources_.empty(); }
  bool has(int source) const { return column(source) >= 0; }
  /// S Sigma S^T, the covariance the pose errors add to the estimate.
  Matrix7d covariance() const;
  /// S Sigma[:, r]: cross-covariance of the estimate's error and source r's error (zero if unknown).
  Eigen::Matrix<double, 7, 3> cross_covariance(int source) const;
  /// b^ of a source (zero if unknown) and its covariance block (zero if unknown).
  Eigen::Vector3d estimate(int source) const;
  Eigen::Matrix3d source_covariance(int source) const;
  /// S = a S (the estimate transformed or propagated by a).
  void premultiply(const Matrix7d& a);
  /// S_r += ds; an unknown source is added first with b^ = 0 and its prior covariance.
  void add(int source, const Eigen::Matrix3d& prior_covariance, const Eigen::Matrix<double, 7, 3>& ds);
  /// From a joint fit: the sources, their estimate (3 each), covariance, and S.
  void set(std::vector<int> sources, const Eigen::VectorXd& estimate, const Eigen::MatrixXd& covariance,
           const Eigen::Matrix<double, 7, Eigen::Dynamic>& sensitivity);

 private:
  int column(int source) const;
  std::vector<int> sources_;
  Eigen::VectorXd estimate_;
  Eigen::MatrixXd covariance_;
  Eigen::Matrix<double, 7, Eigen::Dynamic> s_;
};

}  // namespace msl::trajectory_estimator
