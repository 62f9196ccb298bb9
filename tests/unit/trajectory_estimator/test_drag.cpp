// The drag coefficient estimated per flight (7th unknown of the ML fit with a Gaussian prior, 7th state of
// the EKF). GIVEN a high lob (12 m/s at 45 deg, Cd 0.35, apex 3.4 m, landing 15 m away) seen from behind by a
// still robot, 0.1 px pixel noise, +-1 ms stamp jitter; 500 Monte Carlo runs per case, seeds stated per test.
// The bounds are Cramer-Rao bounds at the true trajectory: 7x7 with the estimator's Cd prior, 6x6 with Cd
// known.
#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include "msl/trajectory_estimator/drag_learning.hpp"
#include "msl/trajectory_estimator/ekf.hpp"
#include "msl/trajectory_estimator/measurement.hpp"
#include "msl/trajectory_estimator/ml_estimator.hpp"
#include "msl/trajectory_estimator/predictions.hpp"
#include "scene_sim.hpp"

namespace msl::trajectory_estimator {
namespace {

constexpr double kTrueCd = 0.35;

sim::Kick high_lob() {
  sim::Kick k;
  const double el = 45.0 * M_PI / 180.0, heading = 0.1;
  k.x0 << -6.0, 0.5, sim::kBallRadius, 12.0 * std::cos(el) * std::cos(heading),
      12.0 * std::cos(el) * std::sin(heading), 12.0 * std::sin(el);
  k.model = MotionModelType::kDrag;
  k.physics.drag_coefficient = kTrueCd;
  return k;
}

sim::RobotMotion behind() {
  sim::RobotMotion r = sim::static_robot();
  r.start = geometry::PlanarPose{-9.0, -0.5, 0.0};
  return r;
}

// Landing point (x, y) of the flight state [p; v; cd] under `model` (drag coefficient from the state).
std::optional<Eigen::Vector2d> landing(const MotionModel& model, const Vector7d& x) {
  const MotionModel m = model.with_drag_coefficient(x[6]);
  const auto t = m.time_to_floor(x.head<6>(), 10.0);
  if (!t) return std::nullopt;
  return m.propagate(x.head<6>(), *t).head<2>();
}

struct Bound {
  Matrix7d covariance = Matrix7d::Zero();  // of [p0; v0; cd] (cd row/col zero when known)
  double landing_sigma_m = 0.0;
};

// CRLB from the noise-free circles at the true poses, with the measurement model of the fit.
Bound crlb(const sim::Observation& obs, const geometry::PinholeCamera& camera, const MeasurementParams& mp,
           const PhysicsParams& physics, bool cd_unknown, double pixel_sigma_px) {
  const MotionModel model(MotionModelType::kDrag, physics);
  Vector7d x0;
  x0 << obs.truth.front(), kTrueCd;
  const int np = cd_unknown ? 7 : 6;
  Eigen::MatrixXd info = Eigen::MatrixXd::Zero(np, np);
  if (cd_unknown) info(6, 6) = 1.0 / (physics.drag_coefficient_sigma * physics.drag_coefficient_sigma);
  const TimeNs t_ref = obs.measurements.front().stamp;
  for (std::size_t k = 0; k < obs.measurements.size(); ++k) {
    BallCandidate c = obs.clean_candidates[k];
    c.sigma_center_px = c.sigma_radius_px = pixel_sigma_px;
    const auto m =
        make_measurement(c, obs.measurements[k].stamp, camera, obs.true_poses[k], mp, sim::kBallRadius);
    Eigen::Matrix<double, 6, 7> phi;
    const Vector6d x = model.propagate_flight(x0, to_seconds(obs.measurements[k].stamp - t_ref), &phi);
    const Eigen::Matrix3d r =
        m.measurement->covariance +
        stamp_covariance(x.head<3>(), x.tail<3>(), m.measurement->camera_position, mp.stamp_sigma_s);
    const Eigen::MatrixXd h =
        (measurement_jacobian(x.head<3>(), m.measurement->camera_position) * phi.topRows<3>()).leftCols(np);
    info += h.transpose() * r.ldlt().solve(h);
  }
  Bound b;
  b.covariance.topLeftCorner(np, np) = info.inverse();
  Eigen::Matrix<double, 2, 7> j = Eigen::Matrix<double, 2, 7>::Zero();
  for (int i = 0; i < np; ++i) {
    const double h = 1e-5 * std::max(1.0, std::abs(x0[i]));
    Vector7d xp = x0, xm = x0;
    xp[i] += h;
    xm[i] -= h;
    j.col(i) = (*landing(model, xp) - *landing(model, xm)) / (2.0 * h);
  }
  b.landing_sigma_m = std::sqrt((j * b.covariance * j.transpose()).trace());
  return b;
}

struct DragMc {
  double cd_rmse = 0.0, cd_bias = 0.0, cd_nees = 0.0;
  double landing_rmse_m = 0.0;
  double mean_nees7 = 0.0;
  Bound bound;
  int runs = 0, usable = 0;
};

DragMc run(int frames, bool cd_unknown, unsigned seed, int runs = 500) {
  const auto camera = sim::default_camera();
  const sim::Kick kick = high_lob();
  PhysicsParams physics;  // shipped prior: Cd 0.3 +- 0.1
  physics.estimate_drag_coefficient = cd_unknown;
  if (!cd_unknown) physics.drag_coefficient = kTrueCd;
  const MotionModel model(MotionModelType::kDrag, physics);
  MlParams mlp;
  const MlEstimator ml(mlp, model);
  MeasurementParams mp;
  sim::ObserveOptions opt;
  opt.max_measurements = frames;
  opt.pixel_sigma_px = 0.1;
  std::mt19937 rng(seed);
  DragMc s;
  double cd_sq = 0.0, cd_sum = 0.0, land_sq = 0.0;
  for (int r = 0; r < runs; ++r) {
    const sim::Observation obs = sim::observe(kick, behind(), camera, mp, opt, &rng);
    EXPECT_EQ(static_cast<int>(obs.measurements.size()), frames);
    if (r == 0) s.bound = crlb(obs, camera, mp, physics, cd_unknown, opt.pixel_sigma_px);
    const MlResult fit = ml.fit(obs.measurements, obs.measurements.front().stamp);
    if (!fit.verdict.solver_usable) continue;
    s.usable += fit.verdict.usable() ? 1 : 0;
    Vector7d truth;
    truth << obs.truth.front(), kTrueCd;
    const Vector7d e = fit.flight.state - truth;
    const int np = cd_unknown ? 7 : 6;
    s.mean_nees7 += e.head(np).dot(fit.flight.covariance.topLeftCorner(np, np).ldlt().solve(e.head(np)));
    cd_sq += e[6] * e[6];
    cd_sum += e[6];
    const auto l = landing(model, fit.flight.state);
    if (l) land_sq += (*l - kick.impact_point()).squaredNorm();
    ++s.runs;
  }
  s.cd_rmse = std::sqrt(cd_sq / s.runs);
  s.cd_bias = cd_sum / s.runs;
  s.landing_rmse_m = std::sqrt(land_sq / s.runs);
  s.mean_nees7 /= s.runs;
  return s;
}

TEST(Drag, CdEstimateAndLandingReachTheirBounds) {
  // WHEN fitting 20 and 40 frames with Cd unknown, and 20 frames with Cd known
  const DragMc u20 = run(20, true, 8101);
  const DragMc u40 = run(40, true, 8102);
  const DragMc k20 = run(20, false, 8103);
  const DragMc k40 = run(40, false, 8104);
  const double cd_crlb20 = std::sqrt(u20.bound.covariance(6, 6)),
               cd_crlb40 = std::sqrt(u40.bound.covariance(6, 6));
  std::printf(
      "[drag] high lob Cd %.2f | 20 frames: Cd RMSE %.4f (bias %+.4f) CRLB %.4f ratio %.2f, NEES7 %.2f, "
      "landing "
      "RMSE %.3f m (CRLB %.3f) | 40 frames: Cd RMSE %.4f (bias %+.4f) CRLB %.4f ratio %.2f, NEES7 %.2f, "
      "landing "
      "RMSE %.3f m (CRLB %.3f) | Cd known: landing RMSE %.3f m, CRLB %.3f m at 20 frames, RMSE %.3f m, CRLB "
      "%.3f m at 40 | Cd unknown RMSE / known-Cd CRLB: %.2f at 20 frames, %.2f at 40\n",
      kTrueCd, u20.cd_rmse, u20.cd_bias, cd_crlb20, u20.cd_rmse / cd_crlb20, u20.mean_nees7,
      u20.landing_rmse_m, u20.bound.landing_sigma_m, u40.cd_rmse, u40.cd_bias, cd_crlb40,
      u40.cd_rmse / cd_crlb40, u40.mean_nees7, u40.landing_rmse_m, u40.bound.landing_sigma_m,
      k20.landing_rmse_m, k20.bound.landing_sigma_m, k40.landing_rmse_m, k40.bound.landing_sigma_m,
      u20.landing_rmse_m / k20.bound.landing_sigma_m, u40.landing_rmse_m / k40.bound.landing_sigma_m);
  // THEN Cd is estimated to its own bound (the prior's pull included in the bound), consistently,
  EXPECT_LT(u20.cd_rmse / cd_crlb20, 1.3);
  EXPECT_LT(u40.cd_rmse / cd_crlb40, 1.3);
  EXPECT_GT(u40.cd_rmse / cd_crlb40, 0.7);
  EXPECT_LT(cd_crlb40, cd_crlb20);  // more flight, more drag information
  EXPECT_LT(u40.cd_rmse, 0.05);     // within the 0.05 a team needs from a whole high lob
  EXPECT_NEAR(u20.mean_nees7, 7.0, 1.0);
  EXPECT_NEAR(u40.mean_nees7, 7.0, 1.0);
  // AND the landing with Cd unknown is within 1.3x its bound (Cd unknown with the prior). Not within 1.3x the
  // known-Cd bound: that is below the Cd-unknown bound itself (printed: 2.5-3x here, 2.6-3.7x beside the
  // flight at 5-8 m), which no unbiased estimator beats; knowing Cd is worth that much on a high lob.
  EXPECT_LE(u20.landing_rmse_m, 1.3 * u20.bound.landing_sigma_m);
  EXPECT_LE(u40.landing_rmse_m, 1.3 * u40.bound.landing_sigma_m);
  EXPECT_LE(k20.landing_rmse_m, 1.3 * k20.bound.landing_sigma_m);
  EXPECT_GT(u20.bound.landing_sigma_m, k20.bound.landing_sigma_m);
  EXPECT_GE(u20.usable, 490);
}

TEST(Drag, EkfCarriesCdFromTheFitAndNarrowsIt) {
  // GIVEN the ML fit of the first 10 frames of the high lob (Cd unknown), seed 8201
  const auto camera = sim::default_camera();
  const PhysicsParams physics;
  const MotionModel model(MotionModelType::kDrag, physics);
  const MlEstimator ml(MlParams{}, model);
  MeasurementParams mp;
  sim::ObserveOptions opt;
  opt.max_measurements = 40;
  opt.pixel_sigma_px = 0.1;
  std::mt19937 rng(8201);
  double err_fit = 0.0, err_ekf = 0.0, nees = 0.0;
  const int runs = 200;
  for (int r = 0; r < runs; ++r) {
    const sim::Observation obs = sim::observe(high_lob(), behind(), camera, mp, opt, &rng);
    const std::vector<Measurement> head(obs.measurements.begin(), obs.measurements.begin() + 10);
    const MlResult fit = ml.fit(head, head.front().stamp);
    TrajectoryEkf ekf(EkfParams{}, model);
    ekf.initialize(fit.flight, head.back().stamp);
    // WHEN the EKF takes the other 30 frames
    for (std::size_t k = 10; k < obs.measurements.size(); ++k) ekf.update(obs.measurements[k]);
    err_fit += std::pow(fit.flight.drag_coefficient() - kTrueCd, 2) / runs;
    err_ekf += std::pow(ekf.drag_coefficient() - kTrueCd, 2) / runs;
    nees += std::pow(ekf.drag_coefficient() - kTrueCd, 2) / std::pow(ekf.drag_coefficient_sigma(), 2) / runs;
  }
  std::printf("[drag ekf] Cd RMSE after the 10-frame fit %.4f, after 30 EKF updates %.4f, Cd NEES %.2f\n",
              std::sqrt(err_fit), std::sqrt(err_ekf), nees);
  // THEN its Cd error shrinks and its sigma stays honest (1-dof NEES near 1).
  EXPECT_LT(std::sqrt(err_ekf), 0.6 * std::sqrt(err_fit));
  EXPECT_LT(nees, 1.6);
  EXPECT_GT(nees, 0.5);
}

}  // namespace
}  // namespace msl::trajectory_estimator

// The match ball's Cd learned from finished flights (drag_learning.hpp): each flight reported as its
// posterior with the prior its fit used.
namespace msl::trajectory_estimator {
namespace {

// The shipped physics with learning on (as a team estimator has it; off for one robot).
PhysicsParams learning_on() {
  PhysicsParams p;
  p.learn_drag_coefficient = true;
  return p;
}

// A flight whose data alone say Cd = data_cd +- data_sigma, fitted from `prior`: its posterior.
DragPrior posterior_of(const DragPrior& prior, double data_cd, double data_sigma) {
  const double ip = 1.0 / (prior.sigma * prior.sigma), id = 1.0 / (data_sigma * data_sigma);
  return {(prior.mean * ip + data_cd * id) / (ip + id), std::sqrt(1.0 / (ip + id))};
}

TEST(DragLearning, EachFlightNarrowsThePriorDownToTheFlightToFlightSpread) {
  const PhysicsParams physics = learning_on();  // prior 0.3 +- 0.1, flight-to-flight 0.02
  DragLearning learning(physics);
  EXPECT_DOUBLE_EQ(learning.prior().mean, 0.3);
  EXPECT_DOUBLE_EQ(learning.prior().sigma, 0.1);
  // GIVEN flights of a ball of Cd 0.25, each telling it to 0.02
  const DragPrior first = learning.prior();
  EXPECT_EQ(learning.add_flight(posterior_of(first, 0.25, 0.02), first), DragLearning::Outcome::kUsed);
  // THEN the data of the first flight count once, not its prior again: 0.3 + (0.25 - 0.3) * g,
  // g = (0.1^2 - 0.02^2) / (0.1^2 - 0.02^2 + 0.02^2 + 0.02^2)
  const double g = (0.01 - 0.0004) / (0.01 + 0.0004);
  EXPECT_NEAR(learning.prior().mean, 0.3 - 0.05 * g, 1e-9);
  for (int i = 0; i < 20; ++i) {
    const DragPrior p = learning.prior();
    learning.add_flight(posterior_of(p, 0.25, 0.02), p);
  }
  EXPECT_NEAR(learning.prior().mean, 0.25, 0.003);
  // ... and the prior never gets tighter than one ball's spread from flight to flight
  EXPECT_GT(learning.prior().sigma, 0.02);
  EXPECT_LT(learning.prior().sigma, 0.022);
  EXPECT_EQ(learning.counters().flights_used, 21u);
}

TEST(DragLearning, AFlightThatDoesNotObserveCdTeachesNothing) {
  const PhysicsParams physics = learning_on();
  DragLearning learning(physics);
  const DragPrior prior = learning.prior();
  // Its data say 0.5 +- 0.2 (a short flight): worse than drag_learning_max_sigma (0.05)
  EXPECT_EQ(learning.add_flight(posterior_of(prior, 0.5, 0.2), prior), DragLearning::Outcome::kUninformative);
  // Its posterior is the prior widened by the filter's random walk: no information at all
  EXPECT_EQ(learning.add_flight({0.3, 0.11}, prior), DragLearning::Outcome::kUninformative);
  EXPECT_EQ(learning.add_flight({NAN, 0.02}, prior), DragLearning::Outcome::kUninformative);
  EXPECT_DOUBLE_EQ(learning.prior().mean, 0.3);
  EXPECT_DOUBLE_EQ(learning.prior().sigma, 0.1);
  EXPECT_EQ(learning.counters().flights_uninformative, 3u);
}

TEST(DragLearning, OneOutlierIsSetAsideTwoInARowAreAnotherBall) {
  const PhysicsParams physics = learning_on();
  DragLearning learning(physics);
  for (int i = 0; i < 10; ++i) {
    const DragPrior p = learning.prior();
    learning.add_flight(posterior_of(p, 0.25, 0.02), p);
  }
  const DragPrior learned = learning.prior();
  // GIVEN one flight far off (a deflected ball the tracker took for one flight): set aside
  DragPrior p = learning.prior();
  EXPECT_EQ(learning.add_flight(posterior_of(p, 0.45, 0.02), p), DragLearning::Outcome::kInconsistent);
  EXPECT_DOUBLE_EQ(learning.prior().mean, learned.mean);
  // ... a good one clears it
  p = learning.prior();
  EXPECT_EQ(learning.add_flight(posterior_of(p, 0.25, 0.02), p), DragLearning::Outcome::kUsed);
  // GIVEN then two in a row at 0.45: another ball, learned from the configured prior on
  p = learning.prior();
  EXPECT_EQ(learning.add_flight(posterior_of(p, 0.45, 0.02), p), DragLearning::Outcome::kInconsistent);
  p = learning.prior();
  EXPECT_EQ(learning.add_flight(posterior_of(p, 0.45, 0.02), p), DragLearning::Outcome::kReset);
  EXPECT_GT(learning.prior().mean, 0.40);
  EXPECT_EQ(learning.counters().resets, 1u);
  EXPECT_EQ(learning.counters().flights_inconsistent, 2u);
}

TEST(DragLearning, OffWhenCdIsNotEstimatedOrLearningIsOff) {
  PhysicsParams physics;
  EXPECT_FALSE(physics.learn_drag_coefficient);  // one robot's default
  DragLearning off(physics);
  EXPECT_EQ(off.add_flight({0.25, 0.015}, off.prior()), DragLearning::Outcome::kDisabled);
  EXPECT_DOUBLE_EQ(off.prior().sigma, 0.1);
  physics.learn_drag_coefficient = true;
  physics.estimate_drag_coefficient = false;
  DragLearning fixed(physics);
  EXPECT_EQ(fixed.add_flight({0.25, 0.015}, fixed.prior()), DragLearning::Outcome::kDisabled);
}

}  // namespace
}  // namespace msl::trajectory_estimator

namespace msl::trajectory_estimator {
namespace {

TEST(DragLearning, DescribesWhatItKnowsForDiagnostics) {
  PhysicsParams physics = learning_on();
  DragLearning learning(physics);
  EXPECT_EQ(describe(learning), "Cd prior 0.300 +- 0.100 (no flight learned yet)");
  learning.add_flight(posterior_of(learning.prior(), 0.25, 0.02), {0.3, 0.1});
  EXPECT_EQ(describe(learning),
            "Cd 0.254 +- 0.034 learned from 1 flight (0 uninformative, 0 set aside, 0 restarts)");
  physics.learn_drag_coefficient = false;
  EXPECT_EQ(describe(DragLearning(physics)), "Cd prior 0.300 +- 0.100 (learning off)");
}

}  // namespace
}  // namespace msl::trajectory_estimator
