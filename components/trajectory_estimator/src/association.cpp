#include "msl/trajectory_estimator/association.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "msl/trajectory_estimator/hungarian.hpp"
#include "msl/trajectory_estimator/measurement.hpp"

namespace msl::trajectory_estimator {
namespace {

constexpr double kInfeasible = 1e9;

Eigen::Vector3d bearing(const Eigen::Vector3d& z) {
  const double cv = std::cos(z.y());
  return Eigen::Vector3d(cv * std::cos(z.z()), cv * std::sin(z.z()), std::sin(z.y()));
}

}  // namespace

Innovation innovation(const Eigen::Vector3d& z, const Eigen::Matrix3d& r, const Eigen::Vector3d& h,
                      const Eigen::Matrix3d& hph) {
  Innovation out;
  out.y = measurement_residual(z, h);
  const double ratio = z.x() / h.x();
  out.y.x() *= ratio;
  out.distance_row_scale = ratio * ratio;
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(0, 0) = out.distance_row_scale;
  out.s = d * hph * d + r;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(out.s);
  out.nis = (ldlt.info() == Eigen::Success && ldlt.isPositive()) ? out.y.dot(ldlt.solve(out.y))
                                                                 : std::numeric_limits<double>::infinity();
  if (!std::isfinite(out.nis)) out.nis = std::numeric_limits<double>::infinity();
  return out;
}

std::vector<int> assign(const Eigen::MatrixXd& cost) {
  Eigen::MatrixXd c = cost;
  for (int i = 0; i < c.rows(); ++i)
    for (int j = 0; j < c.cols(); ++j)
      if (!(c(i, j) >= 0.0) || !std::isfinite(c(i, j))) c(i, j) = kInfeasible;
  return solve_assignment(c, kInfeasible);
}

std::vector<int> associate_predicted(const std::vector<TrackPrediction>& predictions,
                                     const std::vector<Measurement>& measurements, double gate_nis) {
  std::vector<int> result(measurements.size(), -1);
  if (predictions.empty() || measurements.empty()) return result;
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(static_cast<int>(predictions.size()),
                                                   static_cast<int>(measurements.size()), -1.0);
  for (std::size_t r = 0; r < predictions.size(); ++r) {
    for (std::size_t j = 0; j < measurements.size(); ++j) {
      const Innovation in =
          innovation(measurements[j].z, measurements[j].covariance, predictions[r].h, predictions[r].hph);
      if (in.nis <= gate_nis) cost(static_cast<int>(r), static_cast<int>(j)) = in.nis;
    }
  }
  const std::vector<int> a = assign(cost);
  for (std::size_t r = 0; r < predictions.size(); ++r) {
    if (a[r] >= 0) result[a[r]] = static_cast<int>(r);
  }
  return result;
}

double unfitted_cost(const std::deque<Measurement>& recent, const Measurement& m, const TrackerParams& tp) {
  if (recent.empty()) return -1.0;
  const Measurement& last = recent.back();
  const double dt = to_seconds(m.stamp - last.stamp);
  if (dt <= 0.0) return -1.0;
  Eigen::Vector3d pred = last.z;
  double slack = 0.0;
  if (recent.size() >= 2) {
    const Measurement& prev = recent[recent.size() - 2];
    const double dtp = to_seconds(last.stamp - prev.stamp);
    if (dtp > 0.0) {
      const Eigen::Vector3d rate = measurement_residual(last.z, prev.z) / dtp;
      pred.y() += rate.y() * dt;
      pred.z() = wrap_angle(pred.z() + rate.z() * dt);
      slack = 0.5 * rate.tail<2>().norm() * dt;
    }
  } else {
    slack = tp.tentative_max_speed_mps * dt / std::max(0.5, last.z.x());
  }
  const double gate = tp.tentative_gate_sigma_rad + slack;
  const Eigen::Vector3d a = bearing(pred), b = bearing(m.z);
  const double ang = std::atan2(a.cross(b).norm(), a.dot(b));
  if (!(ang <= gate)) return -1.0;
  const double range_allow =
      tp.tentative_max_log_range_ratio + tp.tentative_max_speed_mps * dt / std::max(0.5, last.z.x());
  const double lr = std::abs(std::log(m.z.x() / last.z.x()));
  if (!(lr <= range_allow)) return -1.0;
  return 1e-6 + (ang / gate) * (ang / gate) + (lr / range_allow) * (lr / range_allow);
}

double static_cost(const Eigen::Vector3d& point, std::size_t n, const Measurement& m, double pose_sigma_rad,
                   double gate_nis) {
  if (n == 0 || !((point - m.camera_position).norm() > 1e-3)) return -1.0;
  const Eigen::Vector3d y = measurement_residual(m.z, measurement_function(point, m.camera_position));
  // A kicked ball leaves this gate within a frame or two (it rises or moves sideways).
  Eigen::Matrix3d s = m.covariance * (1.0 + 1.0 / static_cast<double>(n));
  s(1, 1) += pose_sigma_rad * pose_sigma_rad;
  s(2, 2) += pose_sigma_rad * pose_sigma_rad;
  const double d2 = y.dot(s.ldlt().solve(y));
  if (!(d2 <= gate_nis)) return -1.0;
  return 1e-6 + d2 / gate_nis;
}

}  // namespace msl::trajectory_estimator
