// Benchmarks: ML fit with 8/15/30 measurements (target < 0.5 ms at 30), drag-free (paper, 6 parameters) and
// the shipped drag model with Cd estimated (7 parameters); EKF update (target < 5 us, 6 and 7 states);
// manager step with 20 candidates and 5 tracks (target < 200 us). Synthetic data from the test scene,
// seed 21.
#include <random>

#include <benchmark/benchmark.h>

#include "msl/trajectory_estimator/ekf.hpp"
#include "msl/trajectory_estimator/measurement.hpp"
#include "msl/trajectory_estimator/ml_estimator.hpp"
#include "msl/trajectory_estimator/track_manager.hpp"
#include "scene_sim.hpp"

namespace msl::trajectory_estimator {
namespace {

sim::Observation lob_observation(int n) {
  std::mt19937 rng(21);
  sim::ObserveOptions opt;
  opt.max_measurements = n;
  return sim::observe(sim::make_lob(9.2, 42.0, Eigen::Vector2d(-7.0, 0.3)), sim::static_robot(),
                      sim::default_camera(), {}, opt, &rng);
}

void BM_MlFit(benchmark::State& state) {
  const sim::Observation obs = lob_observation(static_cast<int>(state.range(0)));
  const MlEstimator ml(MlParams{}, MotionModel());
  for (auto _ : state) {
    MlResult r = ml.fit(obs.measurements, obs.measurements.front().stamp);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_MlFit)->Arg(8)->Arg(15)->Arg(30)->Unit(benchmark::kMicrosecond);

// The shipped model: drag, Cd the 7th unknown with its prior.
void BM_MlFitDragCd(benchmark::State& state) {
  const sim::Observation obs = lob_observation(static_cast<int>(state.range(0)));
  const MlEstimator ml(MlParams{}, MotionModel(MotionModelType::kDrag, PhysicsParams{}));
  for (auto _ : state) {
    MlResult r = ml.fit(obs.measurements, obs.measurements.front().stamp);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_MlFitDragCd)->Arg(8)->Arg(15)->Arg(30)->Unit(benchmark::kMicrosecond);

void BM_EkfUpdateDragCd(benchmark::State& state) {
  const sim::Observation obs = lob_observation(30);
  const MotionModel model(MotionModelType::kDrag, PhysicsParams{});
  const MlEstimator ml(MlParams{}, model);
  const std::vector<Measurement> head(obs.measurements.begin(), obs.measurements.begin() + 10);
  const MlResult fit = ml.fit(head, head.front().stamp);
  TrajectoryEkf base(EkfParams{}, model);
  base.initialize(fit.flight, head.back().stamp);
  const Measurement& m = obs.measurements[10];
  for (auto _ : state) {
    TrajectoryEkf e = base;
    benchmark::DoNotOptimize(e.update(m));
  }
}
BENCHMARK(BM_EkfUpdateDragCd)->Unit(benchmark::kMicrosecond);

void BM_EkfUpdate(benchmark::State& state) {
  const sim::Observation obs = lob_observation(30);
  const MlEstimator ml(MlParams{}, MotionModel());
  const std::vector<Measurement> head(obs.measurements.begin(), obs.measurements.begin() + 10);
  const MlResult fit = ml.fit(head, head.front().stamp);
  TrajectoryEkf base(EkfParams{}, MotionModel());
  base.initialize(fit.estimate, head.back().stamp);
  const Measurement& m = obs.measurements[10];
  for (auto _ : state) {
    TrajectoryEkf e = base;  // same update every iteration (copy included, ~0.05 us)
    benchmark::DoNotOptimize(e.update(m));
  }
}
BENCHMARK(BM_EkfUpdate)->Unit(benchmark::kMicrosecond);

// 5 balls in flight (EKF phase) + 15 static distractors (rejected tracks absorbing them) = 20 candidates.
// One candidate's measurement: the silhouette circle inverted to the ball's cone, R_k by central differences.
void BM_MakeMeasurement(benchmark::State& state) {
  const auto camera = sim::default_camera();
  const geometry::Pose3 pose = sim::static_robot().camera_pose(0.0);
  const auto c = sim::render(pose.transform(Eigen::Vector3d(1.0, -0.5, 4.0)), pose, camera, nullptr, 0.0);
  if (!c) {
    state.SkipWithError("the ball is not in view");
    return;
  }
  for (auto _ : state) {
    MeasurementResult m = make_measurement(*c, 0, camera, pose, MeasurementParams{}, sim::kBallRadius);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_MakeMeasurement)->Unit(benchmark::kMicrosecond);

void BM_ManagerStep(benchmark::State& state) {
  std::mt19937 rng(21);
  const auto camera = sim::default_camera();
  const sim::RobotMotion robot = sim::static_robot();
  std::vector<sim::Kick> balls;
  for (int i = 0; i < 5; ++i) {
    balls.push_back(sim::make_lob(9.2, 42.0 - 2.0 * i, Eigen::Vector2d(-7.0 + 0.2 * i, -1.5 + 0.8 * i)));
  }
  std::vector<Eigen::Vector3d> distractors;
  for (int i = 0; i < 15; ++i)
    distractors.emplace_back(-7.0 + 0.35 * i, -2.5 + 0.33 * i, 0.11 + 0.1 * (i % 4));
  const auto frame = [&](int k) {
    const double t = 0.02 + k / sim::kFps;
    std::vector<BallCandidate> c;
    for (const auto& b : balls)
      if (auto x = sim::render(b.at(t).head<3>(), robot.camera_pose(t), camera, &rng)) c.push_back(*x);
    for (const auto& d : distractors)
      if (auto x = sim::render(d, robot.camera_pose(t), camera, &rng)) c.push_back(*x);
    return c;
  };
  TrackManager manager;
  const int warm = 14;
  for (int k = 0; k < warm; ++k)
    manager.process_frame(sim::stamp_of(0.02 + k / sim::kFps), robot.camera_pose(0.02 + k / sim::kFps),
                          camera, frame(k));
  const std::vector<BallCandidate> next = frame(warm);
  const double t = 0.02 + warm / sim::kFps;
  std::size_t ekf_tracks = 0;
  for (auto _ : state) {
    state.PauseTiming();
    TrackManager m = manager;
    state.ResumeTiming();
    const FrameOutput out = m.process_frame(sim::stamp_of(t), robot.camera_pose(t), camera, next);
    ekf_tracks = 0;
    for (const auto& o : out.tracks) ekf_tracks += o.phase == TrackPhase::kEkf;
    benchmark::DoNotOptimize(out);
  }
  state.counters["candidates"] = static_cast<double>(next.size());
  state.counters["ekf_tracks"] = static_cast<double>(ekf_tracks);
  state.counters["tracks_total"] = static_cast<double>(manager.track_count());
}
BENCHMARK(BM_ManagerStep)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace msl::trajectory_estimator

BENCHMARK_MAIN();
