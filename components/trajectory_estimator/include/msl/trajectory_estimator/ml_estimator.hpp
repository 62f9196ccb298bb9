// Maximum Likelihood batch fit of a flight segment (paper section 3.4, eq. 11-12): state x = [p; v] at t_ref
// minimising sum_k (z_k - h(x, k))^T R_k^-1 (z_k - h(x, k)), solved with Ceres from a closed-form start.
#pragma once

#include <optional>
#include <vector>

#include "msl/trajectory_estimator/drag_learning.hpp"
#include "msl/trajectory_estimator/motion_model.hpp"
#include "msl/trajectory_estimator/params.hpp"
#include "msl/trajectory_estimator/pose_bias.hpp"
#include "msl/trajectory_estimator/types.hpp"

namespace msl::trajectory_estimator {

/// Is the fit good enough to report / seed an EKF? All fields must hold for usable().
struct MlVerdict {
  bool enough_measurements = false;  ///< N >= MlParams::min_measurements
  bool solver_usable = false;        ///< Ceres Summary::IsSolutionUsable() and a finite state
  bool cost_consistent = false;      ///< chi2 = sum of whitened squared residuals <= chi2inv(p, 3N - 6)
  bool covariance_ok = false;  ///< covariance positive definite and position/velocity sigmas under limits
  bool usable() const { return enough_measurements && solver_usable && cost_consistent && covariance_ok; }
  /// The first test that failed (too_few, solver, cost, covariance), or "" when usable.
  const char* failure() const {
    if (!enough_measurements) return "too_few";
    if (!solver_usable) return "solver";
    if (!cost_consistent) return "cost";
    if (!covariance_ok) return "covariance";
    return "";
  }
};

/// Result of a fit. covariance = (J^T R^-1 J)^-1 at the solution: with measurements that share a
/// flight-constant pose error (pose_bias.hpp), the marginal of the state over the jointly fitted errors.
struct MlResult {
  StateEstimate estimate;        ///< state at t_ref (estimate.stamp = t_ref) and its covariance
  FlightEstimate flight;         ///< the same with the drag coefficient (estimated, or fixed: zero variance)
  PoseBiasTerms pose_bias;       ///< the fitted pose errors and the state's sensitivity S to them, at t_ref
  double chi2 = 0.0;             ///< sum_k e_k^T R_k^-1 e_k at the solution (2 x Ceres cost)
  int dof = 0;                   ///< 3N - 6
  double normalized_cost = 0.0;  ///< chi2 / dof (about 1 for a consistent fit)
  int measurements = 0;          ///< N
  int iterations = 0;            ///< Ceres iterations
  DragPrior drag_prior;          ///< the Cd prior of the fit (sigma 0 when Cd is not estimated)
  MlVerdict verdict;
};

/// ML batch estimator; copyable, stateless between fits.
class MlEstimator {
 public:
  static constexpr int kMaxPoseSources = 5;  ///< an MSL team
  MlEstimator(const MlParams& params, const MotionModel& model);

  /// Fits the measurements (any order; stamps relative to t_ref). initial_guess: state at t_ref to start from
  /// (e.g. the previous fit); otherwise the closed-form initialisation. With a drag model that estimates Cd
  /// (PhysicsParams::estimate_drag_coefficient) Cd is a 7th unknown with a Gaussian prior
  /// (drag_coefficient, drag_coefficient_sigma) and bounds; drag_guess starts it elsewhere than the prior.
  /// Measurements with a pose_source share that source's error b, a 3-parameter block with its prior
  /// N(0, pose_bias_covariance) (R_k without D Sigma D^T): up to kMaxPoseSources sources, the others' errors
  /// stay white in R_k.
  MlResult fit(const std::vector<Measurement>& measurements, TimeNs t_ref,
               const std::optional<Vector6d>& initial_guess = std::nullopt,
               const std::optional<double>& drag_guess = std::nullopt) const;

  /// Closed-form start: weighted linear least squares of p0 + v t (- g t^2 / 2 e_z for flight models) through
  /// the back-projected points, each weighted by its covariance G R_k G^T. None with < 2 measurements.
  std::optional<Vector6d> closed_form_initialization(const std::vector<Measurement>& measurements,
                                                     TimeNs t_ref) const;

  const MlParams& params() const { return params_; }
  const MotionModel& model() const { return model_; }

 private:
  MlParams params_;
  MotionModel model_;
};

/// Whitening matrix W with W^T W = R^-1 (upper Cholesky factor of R^-1).
Eigen::Matrix3d sqrt_information(const Eigen::Matrix3d& covariance);

}  // namespace msl::trajectory_estimator
