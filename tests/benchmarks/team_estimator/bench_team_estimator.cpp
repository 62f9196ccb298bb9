// Benchmark: one team step, 3 robots x 10 candidates (target < 0.5 ms). Each robot sees two balls in
// flight (EKF phase by then) and 8 static distractors of its own, 4-6 m in front of it; frames carry a
// self-localisation covariance, so the fits run their pose-error terms. A step is all three robots' frames of
// one camera period, added and released. Synthetic data from the estimator's test scene, seed 21.
#include <random>

#include <benchmark/benchmark.h>

#include "msl/team_estimator/team_fusion.hpp"
#include "scene_sim.hpp"

namespace msl::team_estimator {
namespace {

namespace te = trajectory_estimator;
namespace sim = trajectory_estimator::sim;

void BM_TeamStep(benchmark::State& state) {
  std::mt19937 rng(21);
  const auto camera = sim::default_camera();
  std::vector<sim::RobotMotion> robots(3);
  robots[0] = sim::static_robot();
  robots[1].start = geometry::PlanarPose{-6.0, -7.5, 71.6 * M_PI / 180.0};
  robots[2].start = geometry::PlanarPose{-6.5, 7.0, -75.0 * M_PI / 180.0};
  const std::vector<sim::Kick> balls = {sim::make_lob(9.2, 42.0, Eigen::Vector2d(-7.0, -1.0)),
                                        sim::make_lob(8.8, 38.0, Eigen::Vector2d(-6.5, 1.0))};
  std::vector<std::vector<Eigen::Vector3d>> distractors(3);  // per robot, in its camera's view
  for (std::size_t r = 0; r < 3; ++r) {
    const geometry::Pose3 camera_pose = robots[r].camera_pose(0.0);
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d in_camera(-1.4 + 0.4 * i, 0.2 - 0.1 * (i % 3),
                                      4.0 + 0.25 * i);  // x right, z ahead
      distractors[r].push_back(camera_pose.transform(in_camera));
    }
  }
  TeamParams params;
  for (int r = 0; r < 3; ++r) params.robots.push_back({"/robot" + std::to_string(r + 1), 0.0});
  params.latency_s = 0.0;
  Eigen::Matrix3d pose_covariance = Eigen::Matrix3d::Zero();
  pose_covariance.diagonal() << 0.05 * 0.05, 0.05 * 0.05, 0.005 * 0.005;
  const auto frames = [&](int k) {
    std::vector<TeamFrame> out;
    for (int r = 0; r < 3; ++r) {
      const double t = 0.02 + k / sim::kFps + 0.004 * r;
      TeamFrame f;
      f.robot = params.robots[static_cast<std::size_t>(r)].name;
      f.stamp = sim::stamp_of(t);
      f.T_world_camera = robots[static_cast<std::size_t>(r)].camera_pose(t);
      f.camera = camera;
      f.pose_covariance = pose_covariance;
      for (const auto& b : balls)
        if (auto c = sim::render(b.at(t).head<3>(), f.T_world_camera, camera, &rng))
          f.candidates.push_back(*c);
      for (const auto& d : distractors[static_cast<std::size_t>(r)])
        if (auto c = sim::render(d, f.T_world_camera, camera, &rng)) f.candidates.push_back(*c);
      out.push_back(std::move(f));
    }
    return out;
  };
  TeamFusion fusion(params);
  const int warm = 14;
  for (int k = 0; k < warm; ++k) {
    for (TeamFrame& f : frames(k)) fusion.add(f, f.stamp);
    fusion.process(sim::stamp_of(0.02 + k / sim::kFps + 0.01));
  }
  const std::vector<TeamFrame> next = frames(warm);
  std::size_t candidates = 0, ekf_tracks = 0;
  for (const TeamFrame& f : next) candidates += f.candidates.size();
  for (auto _ : state) {
    state.PauseTiming();
    TeamFusion step = fusion;
    state.ResumeTiming();
    for (const TeamFrame& f : next) step.add(f, f.stamp);
    const auto out = step.process(next.back().stamp, true);
    ekf_tracks = 0;
    for (const auto& t : out.back().tracks) ekf_tracks += t.phase == te::TrackPhase::kEkf;
    benchmark::DoNotOptimize(out);
  }
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["ekf_tracks"] = static_cast<double>(ekf_tracks);
}
BENCHMARK(BM_TeamStep)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace msl::team_estimator

BENCHMARK_MAIN();
