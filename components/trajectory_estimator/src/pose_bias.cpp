#include "msl/trajectory_estimator/pose_bias.hpp"

#include <utility>

#include "msl/trajectory_estimator/measurement.hpp"

namespace msl::trajectory_estimator {

Eigen::Matrix3d pose_bias_jacobian(const Eigen::Vector3d& p_world, const Eigen::Vector3d& camera_world) {
  const Eigen::Matrix3d j = measurement_jacobian(p_world, camera_world);
  Eigen::Matrix3d d;
  d << j.col(0), j.col(1), Eigen::Vector3d::UnitZ();
  return d;
}

int PoseBiasTerms::column(int source) const {
  for (std::size_t i = 0; i < sources_.size(); ++i)
    if (sources_[i] == source) return static_cast<int>(3 * i);
  return -1;
}

Matrix7d PoseBiasTerms::covariance() const {
  if (sources_.empty()) return Matrix7d::Zero();
  const Matrix7d out = s_ * covariance_ * s_.transpose();
  return 0.5 * (out + out.transpose());
}

Eigen::Matrix<double, 7, 3> PoseBiasTerms::cross_covariance(int source) const {
  const int c = column(source);
  if (c < 0) return Eigen::Matrix<double, 7, 3>::Zero();
  return s_ * covariance_.middleCols<3>(c);
}

Eigen::Vector3d PoseBiasTerms::estimate(int source) const {
  const int c = column(source);
  return c < 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(estimate_.segment<3>(c));
}

Eigen::Matrix3d PoseBiasTerms::source_covariance(int source) const {
  const int c = column(source);
  return c < 0 ? Eigen::Matrix3d::Zero() : Eigen::Matrix3d(covariance_.block<3, 3>(c, c));
}

void PoseBiasTerms::premultiply(const Matrix7d& a) {
  if (!sources_.empty()) s_ = a * s_;
}

void PoseBiasTerms::add(int source, const Eigen::Matrix3d& prior_covariance,
                        const Eigen::Matrix<double, 7, 3>& ds) {
  int c = column(source);
  if (c < 0) {
    c = static_cast<int>(s_.cols());
    sources_.push_back(source);
    estimate_.conservativeResize(c + 3);
    estimate_.segment<3>(c).setZero();
    covariance_.conservativeResize(c + 3, c + 3);  // independent of the sources known so far
    covariance_.rightCols<3>().setZero();
    covariance_.bottomRows<3>().setZero();
    covariance_.block<3, 3>(c, c) = prior_covariance;
    s_.conservativeResize(Eigen::NoChange, c + 3);
    s_.middleCols<3>(c).setZero();
  }
  s_.middleCols<3>(c) += ds;
}

void PoseBiasTerms::set(std::vector<int> sources, const Eigen::VectorXd& estimate,
                        const Eigen::MatrixXd& covariance,
                        const Eigen::Matrix<double, 7, Eigen::Dynamic>& s) {
  sources_ = std::move(sources);
  estimate_ = estimate;
  covariance_ = 0.5 * (covariance + covariance.transpose());
  s_ = s;
}

}  // namespace msl::trajectory_estimator
