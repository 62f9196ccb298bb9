// Motion models, predictions (impact, goal line, apex) and the landing-error tests: drag-aware vs drag-free
// fit on drag data (Cd 0.25), moving vs static camera. Seeds stated per test; 500 Monte Carlo runs where a
// statistic is asserted.
#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include "msl/trajectory_estimator/ml_estimator.hpp"
#include "msl/trajectory_estimator/predictions.hpp"
#include "scene_sim.hpp"

namespace msl::trajectory_estimator {
namespace {

TEST(MotionModel, BallisticMatchesPaperEquation7AndJacobian) {
  const MotionModel m(MotionModelType::kBallistic);
  Vector6d x;
  x << 1, 2, 0.11, -6, 0.5, 5;
  Matrix6d f;
  const Vector6d y = m.propagate(x, 0.5, &f);
  EXPECT_NEAR(y[0], 1 - 3.0, 1e-12);
  EXPECT_NEAR(y[2], 0.11 + 2.5 - 0.5 * 9.81 * 0.25, 1e-12);
  EXPECT_NEAR(y[5], 5 - 9.81 * 0.5, 1e-12);
  EXPECT_NEAR(f(0, 3), 0.5, 1e-12);
  // Floor contact: z = radius.
  const auto t = m.time_to_floor(x, 5.0);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(m.propagate(x, *t)[2], 0.11, 1e-9);
  EXPECT_NEAR(*t, 2 * 5 / 9.81, 1e-9);
}

TEST(MotionModel, DragDeceleratesAsQuadraticDragAndJacobianMatchesFiniteDifferences) {
  PhysicsParams p;
  p.drag_coefficient = 0.25;
  const MotionModel m(MotionModelType::kDrag, p);
  Vector6d x;
  x << 0, 0, 0.11, 10, 0, 0;
  // Initial deceleration k v^2 with k = 0.5 rho Cd A / m.
  const double k = 0.5 * 1.2 * 0.25 * M_PI * 0.11 * 0.11 / 0.43;
  EXPECT_NEAR(m.drag_constant(), k, 1e-12);
  const Vector6d y = m.propagate(x, 0.01);
  EXPECT_NEAR((y[3] - 10) / 0.01, -k * 100, 0.05);
  // Deviation from a parabola after 0.5 s at 10 m/s: the ARCHITECTURE's 10-18 cm for Cd 0.2-0.5.
  Vector6d lob;
  lob << 0, 0, 0.11, 7.07, 0, 7.07;
  const double dev = (m.propagate(lob, 0.5) - MotionModel().propagate(lob, 0.5)).head<3>().norm();
  std::printf("[drag] Cd 0.25: k = %.5f 1/m, deviation from the parabola after 0.5 s at 10 m/s: %.3f m\n", k,
              dev);
  EXPECT_GT(dev, 0.08);
  EXPECT_LT(dev, 0.2);
  Matrix6d f;
  m.propagate(lob, 0.7, &f);
  for (int i = 0; i < 6; ++i) {
    Vector6d h = Vector6d::Zero();
    h[i] = 1e-6;
    const Vector6d fd = (m.propagate(lob + h, 0.7) - m.propagate(lob - h, 0.7)) / 2e-6;
    EXPECT_NEAR((f.col(i) - fd).norm(), 0.0, 1e-6);
  }
}

TEST(MotionModel, RollingStopsAndBounceAppliesRestitution) {
  PhysicsParams p;
  const MotionModel roll(MotionModelType::kRolling, p);
  Vector6d x;
  x << 0, 0, 0.11, 3, 0, 0;
  const Vector6d y = roll.propagate(x, 10.0);  // stops after 5 s at 0.6 m/s^2
  EXPECT_NEAR(y[0], 9.0 / (2 * 0.6), 1e-6);
  EXPECT_NEAR(y[3], 0.0, 1e-6);
  EXPECT_FALSE(roll.time_to_floor(x, 5.0).has_value());
  const MotionModel flight(MotionModelType::kBallistic, p);
  Vector6d c;
  c << 1, 1, 0.11, -5, 0, -4;
  const Vector6d b = flight.bounce(c);
  EXPECT_NEAR(b[5], 0.65 * 4, 1e-12);
  EXPECT_NEAR(b[3], -5 * 0.8, 1e-12);
}

// Linearised covariances of the predictions against the spread of sampled states (seed 77, 4000 samples).
TEST(Predictions, CovariancesMatchSampledStates) {
  const MotionModel m(MotionModelType::kBallistic);
  StateEstimate e;
  e.stamp = 1'000'000'000;
  e.state << -4, 0.5, 1.0, -7, 0.2, 3;
  Matrix6d a = Matrix6d::Random() * 0.02;
  e.covariance = a * a.transpose() + 1e-4 * Matrix6d::Identity();
  const auto impact = predict_floor_impact(e, m, 3.0);
  const auto goal = predict_goal_crossing(e, m, -11.0, 1.0, 1.0, 3.0);
  const auto apex = predict_apex(e, m, 3.0);
  ASSERT_TRUE(impact && apex);
  EXPECT_FALSE(goal.has_value());  // lands at x ~ -10 before the goal line
  // Apex analytic.
  EXPECT_NEAR(apex->point.z(), 1.0 + 9.0 / (2 * 9.81), 1e-9);
  std::mt19937 rng(77);
  std::normal_distribution<double> n(0, 1);
  const Eigen::LLT<Matrix6d> llt(e.covariance);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  const int samples = 4000;
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < samples; ++i) {
    Vector6d w;
    for (int k = 0; k < 6; ++k) w[k] = n(rng);
    const Vector6d x = e.state + llt.matrixL() * w;
    const double t = *m.time_to_floor(x, 5.0);
    pts.push_back(m.propagate(x, t).head<2>());
    mean += pts.back() / samples;
  }
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose() / (samples - 1);
  EXPECT_NEAR(cov.trace() / impact->covariance.trace(), 1.0, 0.1);
  EXPECT_NEAR((mean - impact->point).norm(), 0.0, 0.05);
}

TEST(Predictions, GoalCrossingBeforeLandingIsReported) {
  const MotionModel m(MotionModelType::kBallistic);
  StateEstimate e;
  e.state << -8, 0.3, 0.6, -9, 0.0, 2.0;
  e.covariance = 1e-4 * Matrix6d::Identity();
  const auto goal = predict_goal_crossing(e, m, -11.0, 1.0, 1.0, 3.0);
  ASSERT_TRUE(goal.has_value());
  const double t = 3.0 / 9.0;
  EXPECT_NEAR(goal->z_m, 0.6 + 2 * t - 0.5 * 9.81 * t * t, 1e-9);
  EXPECT_TRUE(goal->in_goal);
  // dy/dstate: var(y) = var(y0) + t^2 var(vy) (+ the crossing-time term, zero here as vy = 0).
  EXPECT_NEAR(goal->covariance(0, 0), 1e-4 * (1 + t * t), 1e-7);
  // A ball going the other way never crosses.
  e.state[3] = 9;
  EXPECT_FALSE(predict_goal_crossing(e, m, -11.0, 1.0, 1.0, 3.0).has_value());
}

// Landing error of an ML fit of the first n measurements: predicted first contact vs the true one.
struct LandingStats {
  double rmse_m = 0.0;
  double mean_nees2 = 0.0;  // impact point error against its predicted 2x2 covariance
  int runs = 0;
};

LandingStats landing_mc(const sim::Kick& kick, const sim::RobotMotion& robot, const MotionModel& fit_model,
                        const MeasurementParams& mp, const sim::ObserveOptions& opt, int runs,
                        unsigned seed) {
  const auto camera = sim::default_camera();
  MlParams mlp;
  const MlEstimator ml(mlp, fit_model);
  std::mt19937 rng(seed);
  LandingStats s;
  double sq = 0.0, nees = 0.0;
  const Eigen::Vector2d truth = kick.impact_point();
  for (int r = 0; r < runs; ++r) {
    const sim::Observation obs = sim::observe(kick, robot, camera, mp, opt, &rng);
    EXPECT_EQ(static_cast<int>(obs.measurements.size()), opt.max_measurements);
    const MlResult fit = ml.fit(obs.measurements, obs.measurements.front().stamp);
    const auto impact = predict_floor_impact(fit.estimate, fit_model, 3.0);
    if (!impact) continue;
    const Eigen::Vector2d e = impact->point - truth;
    sq += e.squaredNorm();
    nees += e.dot(impact->covariance.inverse() * e);
    ++s.runs;
  }
  s.rmse_m = std::sqrt(sq / s.runs);
  s.mean_nees2 = nees / s.runs;
  return s;
}

TEST(Landing, DragAwareModelHalvesTheLandingErrorOnDragData) {
  // GIVEN a lob of 9.5 m/s at 40 deg flown with drag Cd 0.25 (RK4 truth, 2 ms steps), seen from the side by a
  // static robot at (-4, -6.5) looking across the flight, 20 frames, seed 6001.
  sim::RobotMotion side = sim::static_robot();
  side.start = geometry::PlanarPose{-4.0, -6.5, 1.9};
  sim::Kick kick = sim::make_lob(9.5, 40.0, Eigen::Vector2d(-8.0, 0.0));
  kick.model = MotionModelType::kDrag;
  kick.physics.drag_coefficient = 0.25;
  sim::ObserveOptions opt;
  opt.max_measurements = 20;
  PhysicsParams fit_physics;
  fit_physics.drag_coefficient = 0.25;
  // WHEN fitting with the drag-free and the drag-aware model on the same data
  const LandingStats free =
      landing_mc(kick, side, MotionModel(MotionModelType::kBallistic), {}, opt, 500, 6001);
  const LandingStats drag =
      landing_mc(kick, side, MotionModel(MotionModelType::kDrag, fit_physics), {}, opt, 500, 6001);
  std::printf(
      "[landing drag data, side view] drag-free RMSE %.3f m (NEES2 %.1f), drag-aware RMSE %.3f m (NEES2 "
      "%.2f), ratio %.2f\n",
      free.rmse_m, free.mean_nees2, drag.rmse_m, drag.mean_nees2, free.rmse_m / drag.rmse_m);
  // THEN the drag-aware landing error is at least 2x smaller.
  EXPECT_GE(free.rmse_m / drag.rmse_m, 2.0);
  EXPECT_LT(drag.mean_nees2, 3.0);

  // For the record: seen from behind the landing point (lob A, robot near our goal) the 20-frame landing
  // error is dominated by range noise, and the drag model helps less (printed, not asserted).
  sim::Kick lob_a = sim::make_lob(9.2, 42.0, Eigen::Vector2d(-7.0, 0.3));
  lob_a.model = MotionModelType::kDrag;
  lob_a.physics.drag_coefficient = 0.25;
  const LandingStats free_a =
      landing_mc(lob_a, sim::static_robot(), MotionModel(MotionModelType::kBallistic), {}, opt, 500, 6002);
  const LandingStats drag_a = landing_mc(
      lob_a, sim::static_robot(), MotionModel(MotionModelType::kDrag, fit_physics), {}, opt, 500, 6002);
  std::printf(
      "[landing drag data, behind] drag-free RMSE %.3f m (NEES2 %.1f), drag-aware RMSE %.3f m (NEES2 %.2f),"
      " ratio %.2f\n",
      free_a.rmse_m, free_a.mean_nees2, drag_a.rmse_m, drag_a.mean_nees2, free_a.rmse_m / drag_a.rmse_m);
  EXPECT_LT(drag_a.rmse_m, free_a.rmse_m);
}

TEST(Landing, MovingCameraWithPoseNoiseWithin1_5xOfStatic) {
  // GIVEN lob A, 20 frames; static robot without pose noise vs a robot driving 1 m/s with the upper body
  // turning 0.5 rad/s, poses sampled at 200 Hz with noise (5 mm, 1 mrad heading) and interpolated at the
  // image stamps.
  const sim::Kick kick = sim::make_lob(9.2, 42.0, Eigen::Vector2d(-7.0, 0.3));
  sim::ObserveOptions opt;
  opt.max_measurements = 20;
  const LandingStats still =
      landing_mc(kick, sim::static_robot(), MotionModel(MotionModelType::kBallistic), {}, opt, 500, 7001);
  sim::ObserveOptions mopt = opt;
  mopt.use_pose_history = true;
  mopt.pose_position_sigma_m = 0.005;
  mopt.pose_heading_sigma_rad = 0.001;
  MeasurementParams mp;  // the pose noise is declared to the measurement model
  mp.pose_position_sigma_m =
      0.005 / std::sqrt(2.0);  // interpolation halves the variance of independent samples
  mp.pose_heading_sigma_rad = 0.001 / std::sqrt(2.0);
  const LandingStats moving =
      landing_mc(kick, sim::moving_robot(), MotionModel(MotionModelType::kBallistic), mp, mopt, 500, 7002);
  std::printf(
      "[landing moving camera] static RMSE %.3f m (NEES2 %.2f), moving+pose noise RMSE %.3f m (NEES2 %.2f),"
      " ratio %.2f\n",
      still.rmse_m, still.mean_nees2, moving.rmse_m, moving.mean_nees2, moving.rmse_m / still.rmse_m);
  EXPECT_LE(moving.rmse_m, 1.5 * still.rmse_m);
  // The predicted impact covariance is honest in both cases (2-dof NEES near 2).
  EXPECT_LT(still.mean_nees2, 3.0);
  EXPECT_LT(moving.mean_nees2, 3.0);
}

}  // namespace
}  // namespace msl::trajectory_estimator
