// EKF (paper section 3.5) consistency with the shipped Q, agreement with the ML batch fit, and the
// initial-state (paper) vs current-state variants. Static camera, lob A (9.2 m/s, 42 deg), ML hand-off at the
// shipped ekf_handoff_measurements, then EKF updates to the end of the visible flight. 500 runs, seed 5001 /
// 5002.
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "msl/trajectory_estimator/chi_square.hpp"
#include "msl/trajectory_estimator/ekf.hpp"
#include "msl/trajectory_estimator/ml_estimator.hpp"
#include "scene_sim.hpp"

namespace msl::trajectory_estimator {
namespace {

const sim::Kick kLobA = sim::make_lob(9.2, 42.0, Eigen::Vector2d(-7.0, 0.3));

struct EkfMc {
  double mean_nees_final = 0.0;
  double nis_inside_fraction = 0.0;
  double ml_ekf_diff_std_m = 0.0;  // std of |p_ekf - p_ml| over the flight (after hand-off), all runs
  double final_pos_rmse_m = 0.0;   // at the last image
  int updates = 0;
  int runs = 0;
  int unusable_fits = 0;  // hand-off fits failing the 0.999 cost test: about 1 in 1000 by construction
};

EkfMc run(EkfVariant variant, int runs, unsigned seed, bool with_ml_comparison) {
  const auto camera = sim::default_camera();
  const EstimatorParams params;
  EkfParams ep = params.ekf;
  ep.variant = variant;
  ep.gate_probability = 0.99999;  // consistency test: do not gate
  const MotionModel model(MotionModelType::kBallistic);
  const MlEstimator ml(params.ml, model);
  const int handoff = params.ml.ekf_handoff_measurements;
  std::mt19937 rng(seed);
  sim::ObserveOptions opt;
  opt.max_measurements = 40;
  EkfMc out;
  double nees_sum = 0.0, pos_sq = 0.0, diff_sq = 0.0;
  int inside = 0, diff_n = 0;
  for (int r = 0; r < runs; ++r) {
    const sim::Observation obs =
        sim::observe(kLobA, sim::static_robot(), camera, params.measurement, opt, &rng);
    const auto& ms = obs.measurements;
    EXPECT_GE(static_cast<int>(ms.size()), 30);
    const TimeNs t_ref = ms.front().stamp;
    std::vector<Measurement> head(ms.begin(), ms.begin() + handoff);
    const MlResult fit = ml.fit(head, t_ref);
    out.unusable_fits += fit.verdict.usable() ? 0 : 1;
    TrajectoryEkf ekf(ep, model);
    ekf.initialize(fit.estimate, head.back().stamp);
    std::optional<Vector6d> ml_guess = fit.estimate.state;
    for (std::size_t k = handoff; k < ms.size(); ++k) {
      const EkfUpdateResult u = ekf.update(ms[k]);
      ++out.updates;
      if (u.nis >= 0.216 && u.nis <= 9.35) ++inside;
      if (with_ml_comparison) {
        head.push_back(ms[k]);
        const MlResult batch = ml.fit(head, t_ref, ml_guess);
        ml_guess = batch.estimate.state;
        const Vector6d p_ml = model.propagate(batch.estimate.state, to_seconds(ms[k].stamp - t_ref));
        const Vector6d p_ekf = ekf.estimate_at(ms[k].stamp).state;
        diff_sq += (p_ekf.head<3>() - p_ml.head<3>()).squaredNorm();
        ++diff_n;
      }
    }
    const StateEstimate e = ekf.estimate_at(ms.back().stamp);
    const Vector6d err = e.state - obs.truth.back();
    nees_sum += err.dot(e.covariance.inverse() * err);
    pos_sq += err.head<3>().squaredNorm();
  }
  out.runs = runs;
  out.mean_nees_final = nees_sum / runs;
  out.nis_inside_fraction = static_cast<double>(inside) / out.updates;
  out.final_pos_rmse_m = std::sqrt(pos_sq / runs);
  out.ml_ekf_diff_std_m = diff_n > 0 ? std::sqrt(diff_sq / diff_n) : 0.0;
  return out;
}

TEST(Ekf, ConsistentWithShippedQ) {
  const int runs = 500;
  const EkfMc s = run(EkfVariant::kInitialState, runs, 5001, true);
  const double lo = chi_square_quantile(0.025, 6.0 * runs) / runs;
  const double hi = chi_square_quantile(0.975, 6.0 * runs) / runs;
  std::printf(
      "[EKF initial-state] mean NEES %.3f band [%.3f, %.3f] (N=%d) | NIS in [0.216, 9.35]: %.4f of %d | "
      "final pos RMSE %.3f m | ML-EKF position diff (rms over flight) %.4f m\n",
      s.mean_nees_final, lo, hi, runs, s.nis_inside_fraction, s.updates, s.final_pos_rmse_m,
      s.ml_ekf_diff_std_m);
  EXPECT_GE(s.mean_nees_final, lo);
  EXPECT_LE(s.mean_nees_final, hi);
  EXPECT_GE(s.nis_inside_fraction, 0.93);
  EXPECT_LE(s.unusable_fits, 5);         // of 500: the cost test at 0.999 plus the stamp-jitter reweighting
  EXPECT_LE(s.ml_ekf_diff_std_m, 0.02);  // paper section 5: ML and EKF within 2 cm std dev
}

TEST(Ekf, CurrentStateVariantAgainstPaperInitialState) {
  const int runs = 500;
  const EkfMc init = run(EkfVariant::kInitialState, runs, 5002, false);
  const EkfMc cur = run(EkfVariant::kCurrentState, runs, 5002, false);
  std::printf(
      "[EKF compare] initial-state: NEES %.3f, NIS-in %.4f, final pos RMSE %.4f m | current-state: NEES "
      "%.3f, NIS-in %.4f, final pos RMSE %.4f m\n",
      init.mean_nees_final, init.nis_inside_fraction, init.final_pos_rmse_m, cur.mean_nees_final,
      cur.nis_inside_fraction, cur.final_pos_rmse_m);
  // Both consistent enough to be usable; the current-state filter pays for its process noise with accuracy.
  EXPECT_GE(cur.nis_inside_fraction, 0.93);
  EXPECT_LE(init.unusable_fits + cur.unusable_fits, 10);
  EXPECT_LT(cur.mean_nees_final, 9.0);
  EXPECT_LT(init.final_pos_rmse_m, 0.1);
  EXPECT_LT(cur.final_pos_rmse_m, 0.15);
}

}  // namespace
}  // namespace msl::trajectory_estimator
