// Measurement model (paper eq. 5, 6, 9, 12): noise-free accuracy over the field of view, exact sphere vs the
// paper's small-angle eq. 6, R_k against the Monte Carlo spread (seed 11, 2000 samples), sigma_dist ~ d^2,
// and the azimuth wrap-around (ML fit of a flight across azimuth +-pi, seed 12, 500 runs).
#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "msl/trajectory_estimator/measurement.hpp"
#include "msl/trajectory_estimator/ml_estimator.hpp"
#include "scene_sim.hpp"

namespace msl::trajectory_estimator {
namespace {

TEST(Measurement, NoiseFreeCandidatesGiveTheTrueMeasurementExactSphereBeatsPaperEq6) {
  const auto camera = sim::default_camera();
  const geometry::Pose3 pose = sim::static_robot().camera_pose(0.0);
  MeasurementParams exact, paper;
  paper.distance_model = DistanceModel::kPaperSmallAngle;
  double max_rel_exact = 0.0, max_rel_paper = 0.0, max_ang = 0.0, max_ang_paper = 0.0;
  for (double d : {2.0, 4.0, 8.0, 12.0}) {
    for (double az : {-0.45, 0.0, 0.45}) {
      for (double el : {-0.15, 0.1, 0.5}) {
        const Eigen::Vector3d axis = pose.rotate(Eigen::Vector3d::UnitZ());
        const double yaw = std::atan2(axis.y(), axis.x()) + az;
        const Eigen::Vector3d p =
            pose.translation +
            d * Eigen::Vector3d(std::cos(el) * std::cos(yaw), std::cos(el) * std::sin(yaw), std::sin(el));
        const auto c = sim::render(p, pose, camera, nullptr, 0.0);
        if (!c) continue;
        const Eigen::Vector3d h = measurement_function(p, pose.translation);
        const auto me = make_measurement(*c, 0, camera, pose, exact, sim::kBallRadius);
        const auto mp = make_measurement(*c, 0, camera, pose, paper, sim::kBallRadius);
        ASSERT_TRUE(me.measurement && mp.measurement);
        max_rel_exact = std::max(max_rel_exact, std::abs(me.measurement->z.x() / h.x() - 1.0));
        max_rel_paper = std::max(max_rel_paper, std::abs(mp.measurement->z.x() / h.x() - 1.0));
        max_ang =
            std::max(max_ang, measurement_residual(me.measurement->z, h).tail<2>().cwiseAbs().maxCoeff());
        max_ang_paper = std::max(max_ang_paper,
                                 measurement_residual(mp.measurement->z, h).tail<2>().cwiseAbs().maxCoeff());
      }
    }
  }
  std::printf(
      "[measurement] noise-free max relative distance error: exact sphere %.2e, paper eq. 6 %.4f; max angle "
      "error %.2e rad (paper eq. 5, the ray through the circle's centre: %.2e rad)\n",
      max_rel_exact, max_rel_paper, max_ang, max_ang_paper);
  // The candidate is the silhouette's circle, as the detector reports it: the exact model inverts it.
  EXPECT_LT(max_rel_exact, 1e-4);
  EXPECT_GT(max_rel_paper, 0.05);
  EXPECT_LT(max_ang, 1e-5);
  EXPECT_GT(max_ang_paper, 5e-4);
}

TEST(Measurement, CovarianceMatchesMonteCarloAndDistanceSigmaGrowsAsDSquared) {
  const auto camera = sim::default_camera();
  const geometry::Pose3 pose = sim::static_robot().camera_pose(0.0);
  const Eigen::Vector3d axis = pose.rotate(Eigen::Vector3d::UnitZ());
  std::mt19937 rng(11);
  double sigma_at[2] = {0, 0};
  int idx = 0;
  for (const double d : {5.0, 10.0}) {
    const Eigen::Vector3d p = pose.translation + d * (axis + Eigen::Vector3d(0, 0.1, 0.05)).normalized();
    const auto clean = sim::render(p, pose, camera, nullptr, 0.0);
    const auto m0 = make_measurement(*clean, 0, camera, pose, {}, sim::kBallRadius);
    const Eigen::Matrix3d r = m0.measurement->covariance;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> zs;
    for (int i = 0; i < 2000; ++i) {
      const auto c = sim::render(p, pose, camera, &rng);
      zs.push_back(make_measurement(*c, 0, camera, pose, {}, sim::kBallRadius).measurement->z);
      mean += zs.back() / 2000.0;
    }
    Eigen::Vector3d var = Eigen::Vector3d::Zero();
    for (const auto& z : zs) var += (z - mean).cwiseAbs2() / 1999.0;
    const Eigen::Vector3d ratio = var.array() / r.diagonal().array();
    std::printf(
        "[measurement] d = %.0f m: sigma_dist %.3f m (d^2 sr / (f R) = %.3f), MC/R variance ratios %.3f %.3f "
        "%.3f\n",
        d, std::sqrt(r(0, 0)), d * d * 0.5 / (554.0 * 0.11), ratio[0], ratio[1], ratio[2]);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ratio[k], 1.0, 0.15 + (k == 0 ? 0.1 : 0.0));
    EXPECT_NEAR(std::sqrt(r(0, 0)) / (d * d * 0.5 / (554.0 * 0.11)), 1.0, 0.1);
    sigma_at[idx++] = std::sqrt(r(0, 0));
  }
  EXPECT_NEAR(sigma_at[1] / sigma_at[0], 4.0, 0.4);
}

TEST(Measurement, AzimuthWrapAround) {
  EXPECT_NEAR(
      measurement_residual(Eigen::Vector3d(1, 0, M_PI - 0.01), Eigen::Vector3d(1, 0, -M_PI + 0.01)).z(),
      -0.02, 1e-12);
  EXPECT_NEAR(wrap_angle(3 * M_PI), M_PI, 1e-12);
  // GIVEN a robot on the opponent half looking towards -x (azimuth +-pi) and a flight crossing azimuth pi.
  sim::RobotMotion robot;
  robot.start = geometry::PlanarPose{9.0, 0.0, M_PI};
  sim::Kick kick;
  kick.x0 << 1.0, 0.8, 0.11, 6.0, -4.0, 5.5;
  const auto camera = sim::default_camera();
  std::mt19937 rng(12);
  sim::ObserveOptions opt;
  opt.max_measurements = 15;
  const MlEstimator ml(MlParams{}, MotionModel());
  double nees = 0.0;
  int crossings = 0;
  for (int r = 0; r < 500; ++r) {
    const auto obs = sim::observe(kick, robot, camera, {}, opt, &rng);
    ASSERT_EQ(obs.measurements.size(), 15u);
    bool pos = false, neg = false;
    for (const auto& m : obs.measurements) (m.z.z() > 0 ? pos : neg) = true;
    crossings += pos && neg;
    const MlResult fit = ml.fit(obs.measurements, obs.measurements.front().stamp);
    ASSERT_TRUE(fit.verdict.usable());
    const Vector6d e = fit.estimate.state - obs.truth.front();
    nees += e.dot(fit.estimate.covariance.inverse() * e) / 500.0;
  }
  std::printf("[measurement] flight across azimuth +-pi: %d/500 runs with both signs, ML mean NEES %.2f\n",
              crossings, nees);
  EXPECT_EQ(crossings, 500);
  EXPECT_NEAR(nees, 6.0, 0.6);
}

}  // namespace
}  // namespace msl::trajectory_estimator
