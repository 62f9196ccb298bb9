// Paper section 3.4 (eq. 11 with the slip fixed: the cost is the sum, the estimate its argmin; eq. 12 with
// the arcsin argument height / distance).
#include "msl/trajectory_estimator/ml_estimator.hpp"

#include <cmath>
#include <memory>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>

#include "motion_impl.hpp"
#include "msl/trajectory_estimator/chi_square.hpp"
#include "msl/trajectory_estimator/measurement.hpp"

namespace msl::trajectory_estimator {
namespace {

/// Residual of one measurement, whitened by sqrt-information: W (z_k - h(f(x0, t_k - t_ref))) (eq. 11-12).
class MeasurementResidual {
 public:
  MeasurementResidual(const Measurement& m, double dt_s, const detail::MotionConstants& motion)
      : z_(m.z),
        camera_(m.camera_position),
        sqrt_info_(sqrt_information(m.covariance)),
        dt_(dt_s),
        motion_(motion) {}

  template <typename T>
  bool operator()(const T* x0, T* residual) const {
    using std::asin;
    using std::atan2;
    using std::cos;
    using std::sin;
    using std::sqrt;
    T x[6];
    detail::propagate(x0, dt_, motion_, x);
    const T dx = x[0] - camera_.x();
    const T dy = x[1] - camera_.y();
    const T dz = x[2] - camera_.z();
    const T dist = sqrt(dx * dx + dy * dy + dz * dz);
    T e[3];
    // Distance residual in inverse-distance space, expressed in metres: (z0 - d) z0 / d = z0^2 (1/d - 1/z0).
    // The apparent radius (~ 1/d) is what carries Gaussian noise, so this is the exact likelihood to first
    // order and removes the bias of weighting far (over-estimated) distances by R_k computed at z0.
    e[0] = (z_.x() - dist) * (z_.x() / dist);
    e[1] = z_.y() - asin(dz / dist);
    const T dh = z_.z() - atan2(dy, dx);
    e[2] = atan2(sin(dh), cos(dh));  // azimuth wrap-around
    for (int r = 0; r < 3; ++r) {
      residual[r] = sqrt_info_(r, 0) * e[0] + sqrt_info_(r, 1) * e[1] + sqrt_info_(r, 2) * e[2];
    }
    return true;
  }

  static ceres::CostFunction* Create(const Measurement& m, double dt_s,
                                     const detail::MotionConstants& motion) {
    return new ceres::AutoDiffCostFunction<MeasurementResidual, 3, 6>(
        new MeasurementResidual(m, dt_s, motion));
  }

 private:
  Eigen::Vector3d z_;
  Eigen::Vector3d camera_;
  Eigen::Matrix3d sqrt_info_;
  double dt_;
  detail::MotionConstants motion_;
};

}  // namespace

Eigen::Matrix3d sqrt_information(const Eigen::Matrix3d& covariance) {
  const Eigen::Matrix3d info = covariance.inverse();
  Eigen::LLT<Eigen::Matrix3d> llt(0.5 * (info + info.transpose()));
  if (llt.info() != Eigen::Success) {
    // Fall back to the diagonal (should not happen for a valid R_k).
    return covariance.diagonal().cwiseMax(1e-18).cwiseInverse().cwiseSqrt().asDiagonal();
  }
  return llt.matrixU();
}

MlEstimator::MlEstimator(const MlParams& params, const MotionModel& model) : params_(params), model_(model) {}

std::optional<Vector6d> MlEstimator::closed_form_initialization(const std::vector<Measurement>& ms,
                                                                TimeNs t_ref) const {
  if (ms.size() < 2) return std::nullopt;
  const double g = model_.type() == MotionModelType::kRolling ? 0.0 : model_.physics().gravity_mps2;
  Matrix6d info = Matrix6d::Zero();
  Vector6d b = Vector6d::Zero();
  for (const Measurement& m : ms) {
    const double t = to_seconds(m.stamp - t_ref);
    Eigen::Matrix3d gz;
    const Eigen::Vector3d p = back_project(m.z, m.camera_position, &gz);
    const Eigen::Matrix3d c = gz * m.covariance * gz.transpose() + 1e-8 * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d w = c.inverse();
    Eigen::Matrix<double, 3, 6> a;
    a << Eigen::Matrix3d::Identity(), t * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d y = p + Eigen::Vector3d(0.0, 0.0, 0.5 * g * t * t);
    info += a.transpose() * w * a;
    b += a.transpose() * w * y;
  }
  Eigen::LDLT<Matrix6d> ldlt(info);
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  const Vector6d x = ldlt.solve(b);
  if (!x.allFinite()) return std::nullopt;
  return x;
}

MlResult MlEstimator::fit(const std::vector<Measurement>& ms, TimeNs t_ref,
                          const std::optional<Vector6d>& initial_guess) const {
  MlResult out;
  out.estimate.stamp = t_ref;
  out.measurements = static_cast<int>(ms.size());
  out.dof = 3 * out.measurements - 6;
  out.verdict.enough_measurements = out.measurements >= std::max(3, params_.min_measurements);
  std::optional<Vector6d> x0 = initial_guess;
  if (!x0 || !x0->allFinite()) x0 = closed_form_initialization(ms, t_ref);
  if (!x0) return out;

  const auto motion = detail::MotionConstants::from(model_.type(), model_.physics());
  Vector6d x = *x0;
  ceres::Problem problem;
  for (const Measurement& m : ms) {
    problem.AddResidualBlock(MeasurementResidual::Create(m, to_seconds(m.stamp - t_ref), motion), nullptr,
                             x.data());
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = params_.max_iterations;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.num_threads = 1;
  options.function_tolerance = 1e-10;
  options.parameter_tolerance = 1e-10;
  options.gradient_tolerance = 1e-12;
  std::string error;
  if (!options.IsValid(&error)) return out;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.verdict.solver_usable = summary.IsSolutionUsable() && x.allFinite();
  out.estimate.state = x;
  if (!out.verdict.solver_usable) return out;

  // Covariance = (J^T J)^-1 of the whitened Jacobian at the solution.
  double cost = 0.0;
  ceres::CRSMatrix jac;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &jac);
  out.chi2 = 2.0 * cost;
  out.normalized_cost = out.dof > 0 ? out.chi2 / out.dof : INFINITY;
  Matrix6d info = Matrix6d::Zero();
  for (int r = 0; r < jac.num_rows; ++r) {
    Eigen::Matrix<double, 1, 6> row = Eigen::Matrix<double, 1, 6>::Zero();
    for (int k = jac.rows[r]; k < jac.rows[r + 1]; ++k) row[jac.cols[k]] = jac.values[k];
    info += row.transpose() * row;
  }
  Eigen::LLT<Matrix6d> llt(info);
  if (llt.info() == Eigen::Success) {
    out.estimate.covariance = llt.solve(Matrix6d::Identity());
    out.estimate.covariance = 0.5 * (out.estimate.covariance + out.estimate.covariance.transpose());
    const double pos_sigma = std::sqrt(out.estimate.covariance.topLeftCorner<3, 3>().trace());
    const double vel_sigma = std::sqrt(out.estimate.covariance.bottomRightCorner<3, 3>().trace());
    out.verdict.covariance_ok = out.estimate.covariance.allFinite() &&
                                pos_sigma <= params_.max_position_sigma_m &&
                                vel_sigma <= params_.max_velocity_sigma_mps;
  }
  out.verdict.cost_consistent =
      out.dof > 0 && out.chi2 <= chi_square_quantile(params_.cost_probability, static_cast<double>(out.dof));
  return out;
}

}  // namespace msl::trajectory_estimator
