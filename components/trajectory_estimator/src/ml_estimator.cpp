// Paper section 3.4 (eq. 11 with the slip fixed: the cost is the sum, the estimate its argmin; eq. 12 with
// the arcsin argument height / distance).
#include "msl/trajectory_estimator/ml_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>

#include "motion_impl.hpp"
#include "msl/trajectory_estimator/chi_square.hpp"
#include "msl/trajectory_estimator/measurement.hpp"

namespace msl::trajectory_estimator {
namespace {

// Every robot's pose error in one parameter block (slots of 3), so the costs' shapes stay fixed.
constexpr int kBiasParams = 3 * MlEstimator::kMaxPoseSources;

/// Residual of one measurement, whitened by sqrt-information: W (z_k - h(f(x0, t_k - t_ref))) (eq. 11-12).
/// The drag coefficient is a parameter block of its own when it is estimated (CdResidual), else the
/// constant of the motion model. A measurement with a pose-error slot is predicted from the camera its
/// robot's error b corrects: h(p - c + b_xy) + [0, 0, b_yaw].
class MeasurementResidual {
 public:
  MeasurementResidual(const Measurement& m, double dt_s, const detail::MotionConstants& motion,
                      int bias_slot = -1)
      : z_(m.z),
        camera_(m.camera_position),
        sqrt_info_(sqrt_information(m.covariance)),
        dt_(dt_s),
        motion_(motion),
        bias_slot_(bias_slot) {}

  template <typename T>
  bool operator()(const T* x0, T* residual) const {
    T x[6];
    detail::propagate(x0, dt_, motion_, x);
    whitened(x, static_cast<const T*>(nullptr), residual);
    return true;
  }
  template <typename T>
  bool operator()(const T* x0, const T* biases, T* residual) const {
    T x[6];
    detail::propagate(x0, dt_, motion_, x);
    whitened(x, biases, residual);
    return true;
  }

  static ceres::CostFunction* Create(const Measurement& m, double dt_s, const detail::MotionConstants& motion,
                                     int bias_slot) {
    auto* r = new MeasurementResidual(m, dt_s, motion, bias_slot);
    if (bias_slot < 0) return new ceres::AutoDiffCostFunction<MeasurementResidual, 3, 6>(r);
    return new ceres::AutoDiffCostFunction<MeasurementResidual, 3, 6, kBiasParams>(r);
  }

  /// W (z - h(x)) of a ball state x at this measurement's time (biases: the pose-error block, or null).
  template <typename T>
  void whitened(const T* x, const T* biases, T* residual) const {
    using std::asin;
    using std::atan2;
    using std::cos;
    using std::sin;
    using std::sqrt;
    T dx = x[0] - camera_.x();
    T dy = x[1] - camera_.y();
    const T dz = x[2] - camera_.z();
    T yaw(0.0);
    if (biases != nullptr && bias_slot_ >= 0) {
      dx += biases[3 * bias_slot_];
      dy += biases[3 * bias_slot_ + 1];
      yaw = biases[3 * bias_slot_ + 2];
    }
    const T dist = sqrt(dx * dx + dy * dy + dz * dz);
    T e[3];
    // Distance residual in inverse-distance space, expressed in metres: (z0 - d) z0 / d = z0^2 (1/d - 1/z0).
    // The apparent radius (~ 1/d) is what carries Gaussian noise, so this is the exact likelihood to first
    // order and removes the bias of weighting far (over-estimated) distances by R_k computed at z0.
    e[0] = (z_.x() - dist) * (z_.x() / dist);
    e[1] = z_.y() - asin(dz / dist);
    const T dh = z_.z() - atan2(dy, dx) - yaw;
    e[2] = atan2(sin(dh), cos(dh));  // azimuth wrap-around
    for (int r = 0; r < 3; ++r) {
      residual[r] = sqrt_info_(r, 0) * e[0] + sqrt_info_(r, 1) * e[1] + sqrt_info_(r, 2) * e[2];
    }
  }

  Eigen::Vector3d z_;
  Eigen::Vector3d camera_;
  Eigen::Matrix3d sqrt_info_;
  double dt_;
  detail::MotionConstants motion_;
  int bias_slot_ = -1;
};

/// All measurements of a drag-model segment in one cost: the state is propagated once through the sorted
/// measurement times (RK4 from one to the next) instead of from t_ref for each, which is what made a
/// 30-measurement drag fit cost 20x a drag-free one.
class FlightResidual {
 public:
  FlightResidual(std::vector<MeasurementResidual> residuals, std::vector<double> dts,
                 const detail::MotionConstants& motion, bool with_cd)
      : residuals_(std::move(residuals)), dts_(std::move(dts)), motion_(motion), with_cd_(with_cd) {
    for (std::size_t k = 0; k < dts_.size(); ++k) (dts_[k] >= 0.0 ? forward_ : backward_).push_back(k);
    std::sort(forward_.begin(), forward_.end(),
              [&](std::size_t a, std::size_t b) { return dts_[a] < dts_[b]; });
    std::sort(backward_.begin(), backward_.end(),
              [&](std::size_t a, std::size_t b) { return dts_[a] > dts_[b]; });
  }

  template <typename T>
  bool operator()(const T* x0, const T* cd, const T* biases, T* residual) const {
    run(x0, cd[0], biases, residual);
    return true;
  }
  // The second block is Cd (with_cd) or the pose errors.
  template <typename T>
  bool operator()(const T* x0, const T* second, T* residual) const {
    if (with_cd_) {
      run(x0, second[0], static_cast<const T*>(nullptr), residual);
    } else {
      run(x0, fixed_cd<T>(), second, residual);
    }
    return true;
  }
  template <typename T>
  bool operator()(const T* x0, T* residual) const {
    run(x0, fixed_cd<T>(), static_cast<const T*>(nullptr), residual);
    return true;
  }

  static ceres::CostFunction* Create(std::vector<MeasurementResidual> r, std::vector<double> dts,
                                     const detail::MotionConstants& motion, bool with_cd, bool with_biases) {
    const int n = static_cast<int>(3 * r.size());
    auto* f = new FlightResidual(std::move(r), std::move(dts), motion, with_cd);
    if (with_cd && with_biases)
      return new ceres::AutoDiffCostFunction<FlightResidual, ceres::DYNAMIC, 6, 1, kBiasParams>(f, n);
    if (with_cd) return new ceres::AutoDiffCostFunction<FlightResidual, ceres::DYNAMIC, 6, 1>(f, n);
    if (with_biases)
      return new ceres::AutoDiffCostFunction<FlightResidual, ceres::DYNAMIC, 6, kBiasParams>(f, n);
    return new ceres::AutoDiffCostFunction<FlightResidual, ceres::DYNAMIC, 6>(f, n);
  }

 private:
  template <typename T>
  T fixed_cd() const {
    return T(motion_.k_drag / std::max(1e-12, motion_.k_per_cd));
  }
  template <typename T>
  void run(const T* x0, const T& cd, const T* biases, T* residual) const {
    for (const auto* order : {&forward_, &backward_}) {
      T s[6], next[6];
      for (int i = 0; i < 6; ++i) s[i] = x0[i];
      double t = 0.0;
      for (const std::size_t k : *order) {
        detail::propagate_cd(s, dts_[k] - t, motion_, cd, next);
        for (int i = 0; i < 6; ++i) s[i] = next[i];
        t = dts_[k];
        residuals_[k].whitened(s, biases, residual + 3 * k);
      }
    }
  }

  std::vector<MeasurementResidual> residuals_;
  std::vector<double> dts_;
  std::vector<std::size_t> forward_, backward_;
  detail::MotionConstants motion_;
  bool with_cd_ = false;
};

/// Gaussian prior of the drag coefficient: (cd - mean) / sigma. Keeps Cd defined when the flight does not
/// observe it (few frames, slow ball) and adds one residual for one parameter, so the dof stay 3N - 6.
struct CdPrior {
  double mean = 0.0;
  double sigma = 1.0;
  template <typename T>
  bool operator()(const T* cd, T* residual) const {
    residual[0] = (cd[0] - mean) / sigma;
    return true;
  }
  static ceres::CostFunction* Create(double mean, double sigma) {
    return new ceres::AutoDiffCostFunction<CdPrior, 1, 1>(new CdPrior{mean, sigma});
  }
};

/// Prior of one pose-error slot: W b_slot with W^T W = Sigma^-1 (identity for an unused slot, which keeps
/// it at 0). One residual per parameter, so the dof stay 3N - 6.
struct BiasPrior {
  Eigen::Matrix3d w = Eigen::Matrix3d::Identity();
  int slot = 0;
  template <typename T>
  bool operator()(const T* biases, T* residual) const {
    const T* b = biases + 3 * slot;
    for (int r = 0; r < 3; ++r) residual[r] = w(r, 0) * b[0] + w(r, 1) * b[1] + w(r, 2) * b[2];
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Matrix3d& w, int slot) {
    return new ceres::AutoDiffCostFunction<BiasPrior, 3, kBiasParams>(new BiasPrior{w, slot});
  }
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
                          const std::optional<Vector6d>& initial_guess,
                          const std::optional<double>& drag_guess) const {
  MlResult out;
  out.estimate.stamp = t_ref;
  out.flight.stamp = t_ref;
  out.measurements = static_cast<int>(ms.size());
  out.dof = 3 * out.measurements - 6;
  out.verdict.enough_measurements = out.measurements >= std::max(3, params_.min_measurements);
  std::optional<Vector6d> x0 = initial_guess;
  if (!x0 || !x0->allFinite()) x0 = closed_form_initialization(ms, t_ref);
  if (!x0) return out;

  const PhysicsParams& ph = model_.physics();
  const bool with_cd = model_.estimates_drag();
  const auto motion = detail::MotionConstants::from(model_.type(), ph);
  Vector6d x = *x0;
  double cd = ph.drag_coefficient;
  if (with_cd && drag_guess && std::isfinite(*drag_guess))
    cd = std::clamp(*drag_guess, ph.drag_coefficient_min, ph.drag_coefficient_max);
  ceres::Problem problem;
  const MotionModel start_model = model_.with_drag_coefficient(cd);
  const bool drag = model_.type() == MotionModelType::kDrag;
  // Pose-error slots: the sources in order of appearance, each with the prior of its first measurement.
  std::vector<int> sources;
  std::vector<Eigen::Matrix3d> priors;
  for (const Measurement& m : ms) {
    if (m.pose_source < 0 || static_cast<int>(sources.size()) >= kMaxPoseSources) continue;
    if (std::find(sources.begin(), sources.end(), m.pose_source) != sources.end()) continue;
    sources.push_back(m.pose_source);
    priors.push_back(m.pose_bias_covariance);
  }
  const bool with_biases = !sources.empty();
  Eigen::Matrix<double, kBiasParams, 1> biases = Eigen::Matrix<double, kBiasParams, 1>::Zero();
  std::vector<MeasurementResidual> flight;
  std::vector<double> dts;
  for (Measurement m : ms) {
    const double dt = to_seconds(m.stamp - t_ref);
    // Stamp error: R_k grows with the ball's image motion, taken at the starting state (one reweighting).
    const Vector6d at = start_model.propagate(x, dt);
    m.covariance += stamp_covariance(at.head<3>(), at.tail<3>(), m.camera_position, m.stamp_sigma_s);
    const auto slot = std::find(sources.begin(), sources.end(), m.pose_source);
    const int bias_slot = slot == sources.end() ? -1 : static_cast<int>(slot - sources.begin());
    if (bias_slot >= 0) m.covariance -= m.pose_bias_z_covariance;  // the slot carries it
    if (drag) {
      flight.emplace_back(m, dt, motion, bias_slot);
      dts.push_back(dt);
    } else if (bias_slot >= 0) {
      problem.AddResidualBlock(MeasurementResidual::Create(m, dt, motion, bias_slot), nullptr, x.data(),
                               biases.data());
    } else {
      problem.AddResidualBlock(MeasurementResidual::Create(m, dt, motion, -1), nullptr, x.data());
    }
  }
  if (drag) {
    ceres::CostFunction* cost =
        FlightResidual::Create(std::move(flight), std::move(dts), motion, with_cd, with_biases);
    std::vector<double*> blocks = {x.data()};
    if (with_cd) blocks.push_back(&cd);
    if (with_biases) blocks.push_back(biases.data());
    problem.AddResidualBlock(cost, nullptr, blocks);
  }
  if (with_biases) {
    for (int slot = 0; slot < kMaxPoseSources; ++slot) {
      const bool used = slot < static_cast<int>(sources.size());
      const Eigen::Matrix3d w =
          used ? sqrt_information(priors[static_cast<std::size_t>(slot)]) : Eigen::Matrix3d::Identity();
      problem.AddResidualBlock(BiasPrior::Create(w, slot), nullptr, biases.data());
    }
  }
  if (with_cd) {
    out.drag_prior = {ph.drag_coefficient, ph.drag_coefficient_sigma};
    problem.AddResidualBlock(CdPrior::Create(ph.drag_coefficient, std::max(1e-6, ph.drag_coefficient_sigma)),
                             nullptr, &cd);
    problem.SetParameterLowerBound(&cd, 0, ph.drag_coefficient_min);
    problem.SetParameterUpperBound(&cd, 0, ph.drag_coefficient_max);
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
  out.verdict.solver_usable = summary.IsSolutionUsable() && x.allFinite() && std::isfinite(cd);
  out.estimate.state = x;
  out.flight.state << x, (model_.type() == MotionModelType::kDrag ? cd : 0.0);
  if (!out.verdict.solver_usable) return out;

  // Covariance = (J^T J)^-1 of the whitened Jacobian at the solution (7x7 with Cd, prior included; with pose
  // errors the state's marginal over them).
  double cost = 0.0;
  ceres::CRSMatrix jac;
  ceres::Problem::EvaluateOptions eval;
  eval.parameter_blocks = {x.data()};
  if (with_cd) eval.parameter_blocks.push_back(&cd);
  if (with_biases) eval.parameter_blocks.push_back(biases.data());
  problem.Evaluate(eval, &cost, nullptr, nullptr, &jac);
  out.chi2 = 2.0 * cost;
  out.normalized_cost = out.dof > 0 ? out.chi2 / out.dof : INFINITY;
  const int np = with_cd ? 7 : 6;
  const int nb = 3 * static_cast<int>(sources.size());  // used slots; the others are independent of all
  const int n_all = np + nb;
  Eigen::MatrixXd info = Eigen::MatrixXd::Zero(n_all, n_all);
  for (int r = 0; r < jac.num_rows; ++r) {
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n_all);
    for (int k = jac.rows[r]; k < jac.rows[r + 1]; ++k)
      if (jac.cols[k] < n_all) row[jac.cols[k]] = jac.values[k];
    info += row.transpose() * row;
  }
  Eigen::LLT<Eigen::MatrixXd> llt(info);
  if (llt.info() == Eigen::Success) {
    const Eigen::MatrixXd all = llt.solve(Eigen::MatrixXd::Identity(n_all, n_all));
    const Eigen::MatrixXd cov = all.topLeftCorner(np, np);
    if (with_biases) {
      // Hand-off to the EKF's consider terms: error x^ - x = e_n + S (b - b^) with S = -P_xb P_bb^-1 (P_xb is
      // the covariance of x^ - x and b^ - b), so that P_xx = P_n + S P_bb S^T.
      const Eigen::MatrixXd p_bb = all.bottomRightCorner(nb, nb);
      Eigen::Matrix<double, 7, Eigen::Dynamic> sens = Eigen::Matrix<double, 7, Eigen::Dynamic>::Zero(7, nb);
      sens.topRows(np) = -p_bb.llt().solve(all.topRightCorner(np, nb).transpose()).transpose();
      out.pose_bias.set(sources, biases.head(nb), p_bb, sens);
    }
    out.flight.covariance.setZero();
    out.flight.covariance.topLeftCorner(np, np) = 0.5 * (cov + cov.transpose());
    out.estimate.covariance = out.flight.covariance.topLeftCorner<6, 6>();
    const double pos_sigma = std::sqrt(out.estimate.covariance.topLeftCorner<3, 3>().trace());
    const double vel_sigma = std::sqrt(out.estimate.covariance.bottomRightCorner<3, 3>().trace());
    out.verdict.covariance_ok = out.flight.covariance.allFinite() &&
                                pos_sigma <= params_.max_position_sigma_m &&
                                vel_sigma <= params_.max_velocity_sigma_mps;
  }
  out.verdict.cost_consistent =
      out.dof > 0 && out.chi2 <= chi_square_quantile(params_.cost_probability, static_cast<double>(out.dof));
  return out;
}

}  // namespace msl::trajectory_estimator
