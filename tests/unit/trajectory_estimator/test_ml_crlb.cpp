// ML estimator against the Cramer-Rao bound (drag-free truth, static camera, pixel sigma 0.5 px, f = 554 px,
// 30 fps). Monte Carlo: 500 runs per configuration and measurement count, seeds 1000 + config.
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "msl/trajectory_estimator/ml_estimator.hpp"
#include "scene_sim.hpp"

namespace msl::trajectory_estimator {
namespace {

struct McStats {
  Vector6d rmse = Vector6d::Zero();
  Vector6d crlb_sigma = Vector6d::Zero();
  double mean_nees = 0.0;
  double usable_fraction = 0.0;
  double max_ratio() const { return (rmse.array() / crlb_sigma.array()).maxCoeff(); }
};

McStats run_ml_mc(const sim::Kick& kick, int n_meas, int runs, unsigned seed, int min_measurements = 3,
                  DistanceModel distance_model = DistanceModel::kExactSphere, double stamp_jitter_s = 0.001) {
  const auto camera = sim::default_camera();
  const auto robot = sim::static_robot();
  MeasurementParams mp;
  mp.distance_model = distance_model;
  if (stamp_jitter_s == 0.0) mp.stamp_sigma_s = 0.0;
  MlParams mlp;
  mlp.min_measurements = min_measurements;
  const MlEstimator ml(mlp, MotionModel(MotionModelType::kBallistic));
  std::mt19937 rng(seed);
  sim::ObserveOptions opt;
  opt.max_measurements = n_meas;
  opt.stamp_jitter_s = stamp_jitter_s;
  McStats s;
  Vector6d sq = Vector6d::Zero();
  int usable = 0;
  for (int r = 0; r < runs; ++r) {
    const sim::Observation obs = sim::observe(kick, robot, camera, mp, opt, &rng);
    EXPECT_EQ(static_cast<int>(obs.measurements.size()), n_meas);
    if (r == 0) s.crlb_sigma = sim::crlb(obs, camera, MeasurementParams{}).diagonal().cwiseSqrt();
    const MlResult fit = ml.fit(obs.measurements, obs.measurements.front().stamp);
    const Vector6d e = fit.estimate.state - obs.truth.front();
    sq += e.cwiseAbs2();
    s.mean_nees += e.dot(fit.estimate.covariance.inverse() * e) / runs;
    usable += fit.verdict.usable() ? 1 : 0;
  }
  s.rmse = (sq / runs).cwiseSqrt();
  s.usable_fraction = static_cast<double>(usable) / runs;
  return s;
}

void print(const char* name, int n, const McStats& s) {
  const Vector6d ratio = s.rmse.array() / s.crlb_sigma.array();
  std::printf(
      "[ML/CRLB] %s N=%2d RMSE/CRLB x %.3f y %.3f z %.3f vx %.3f vy %.3f vz %.3f | CRLB sigma p %.3f %.3f "
      "%.3f m"
      " v %.3f %.3f %.3f m/s | mean NEES %.2f | usable %.3f\n",
      name, n, ratio[0], ratio[1], ratio[2], ratio[3], ratio[4], ratio[5], s.crlb_sigma[0], s.crlb_sigma[1],
      s.crlb_sigma[2], s.crlb_sigma[3], s.crlb_sigma[4], s.crlb_sigma[5], s.mean_nees, s.usable_fraction);
}

// Configuration A: long lob 9.2 m/s at 42 deg landing 3.5 m in front of the robot (37 visible frames).
const sim::Kick kLobA = sim::make_lob(9.2, 42.0, Eigen::Vector2d(-7.0, 0.3));
// Configuration B: flat lob 9.5 m/s at 25 deg.
const sim::Kick kLobB = sim::make_lob(9.5, 25.0, Eigen::Vector2d(-6.5, -0.3));

TEST(MlCrlb, LongLobEfficientAt15And30Measurements) {
  for (const int n : {8, 15, 30}) {
    const McStats s = run_ml_mc(kLobA, n, 500, 1001);
    print("A(9.2 m/s, 42 deg)", n, s);
    if (n >= 15) {
      for (int i = 0; i < 6; ++i)
        EXPECT_LE(s.rmse[i], 1.25 * s.crlb_sigma[i]) << "component " << i << " N " << n;
    }
  }
}

TEST(MlCrlb, FlatLobEfficientAt15Measurements) {
  for (const int n : {8, 15}) {
    const McStats s = run_ml_mc(kLobB, n, 500, 1002);
    print("B(9.5 m/s, 25 deg)", n, s);
    if (n >= 15) {
      for (int i = 0; i < 6; ++i) EXPECT_LE(s.rmse[i], 1.25 * s.crlb_sigma[i]) << "component " << i;
    }
  }
}

// Smallest safe measurement count: RMSE within 1.25 x CRLB and the ML covariance not over-confident (mean
// NEES < 7.5) for both configurations, so a fit from that many measurements can be trusted with its own
// covariance. Separately: the count from which the verdict (shipped sigma limits 0.5 m / 3 m/s, chi-square)
// is usable in >= 95 % of runs; below it a track in this (far, 10 m) geometry waits for more frames, closer
// balls pass earlier. Prints the table the MlParams::min_measurements default is based on.
TEST(MlCrlb, SmallestSafeMeasurementCount) {
  int smallest_efficient = -1, smallest_usable = -1;
  for (const int n : {4, 5, 6, 7, 8, 10}) {
    const McStats a = run_ml_mc(kLobA, n, 500, 2000 + n, n);
    const McStats b = run_ml_mc(kLobB, n, 500, 3000 + n, n);
    print("A", n, a);
    print("B", n, b);
    const bool efficient =
        a.max_ratio() <= 1.25 && b.max_ratio() <= 1.25 && a.mean_nees < 7.5 && b.mean_nees < 7.5;
    if (efficient && smallest_efficient < 0) smallest_efficient = n;
    if (efficient && a.usable_fraction >= 0.95 && b.usable_fraction >= 0.95 && smallest_usable < 0)
      smallest_usable = n;
  }
  std::printf(
      "[ML] smallest efficient measurement count: %d, usable in >= 95 %% of runs from: %d (shipped "
      "MlParams::min_measurements = %d)\n",
      smallest_efficient, smallest_usable, MlParams{}.min_measurements);
  EXPECT_GT(smallest_efficient, 0);
  EXPECT_GT(smallest_usable, 0);
  EXPECT_LE(smallest_usable, 8);  // at least as good as the paper's 8
  EXPECT_GE(MlParams{}.min_measurements, smallest_efficient);
  // Unusable fits count towards "not ballistic": a real lob must become usable before that rejection.
  EXPECT_LT(smallest_usable - MlParams{}.min_measurements, TrackerParams{}.max_ml_failures);
}

// Paper eq. 6 (small angle, world azimuth difference) against the exact sphere distance, same data (exact
// stamps: the distance model is what differs).
TEST(MlCrlb, ExactSphereDistanceBeatsPaperSmallAngle) {
  const McStats exact = run_ml_mc(kLobA, 15, 500, 4001, 3, DistanceModel::kExactSphere, 0.0);
  const McStats paper = run_ml_mc(kLobA, 15, 500, 4001, 3, DistanceModel::kPaperSmallAngle, 0.0);
  print("A exact-sphere", 15, exact);
  print("A paper-eq6", 15, paper);
  EXPECT_LT(exact.rmse.head<3>().norm(), paper.rmse.head<3>().norm());
}

}  // namespace
}  // namespace msl::trajectory_estimator
