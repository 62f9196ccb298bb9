// Update cost of the nav fuser per IMU sample (predict + gyro update + output + pose histories) and per joint
// sample (predict + wheel odometry update), fed from a pre-generated robot_sim drive (seed 1).
#include <benchmark/benchmark.h>

#include "msl/nav_fuser/nav_fuser.hpp"
#include "msl/robot_sim/sensors.hpp"

namespace {
using namespace msl;

struct Data {
  std::vector<nav_fuser::JointSample> joints;
  std::vector<nav_fuser::ImuSample> imu;
};

const Data& data() {
  static const Data d = [] {
    Data out;
    robot_sim::SensorParams s;
    s.gyro_bias_radps = Eigen::Vector3d(0, 0, 0.01);
    robot_sim::SensorSimulator sim(robot_sim::example_drive_profile(), s);
    robot_sim::SensorBatch b;
    sim.advance_to(from_seconds(60.0), &b);
    for (const auto& j : b.joints)
      out.joints.push_back({j.t, j.left_wheel_rad, j.right_wheel_rad, j.kicker_rad});
    for (const auto& m : b.imu) out.imu.push_back({m.t, m.gyro_radps, m.accel_mps2});
    return out;
  }();
  return d;
}

nav_fuser::NavFuserParams params() {
  nav_fuser::NavFuserParams p;
  p.input.fusion_delay_s = 0.0;  // fuse at once: each iteration measures exactly one sample
  p.initial.x_m = -3.0;
  p.initial.y_m = 1.0;
  p.initial.theta_rad = 0.3;
  return p;
}

// Joints and IMU interleaved; the timed part is one add_imu + process (one output).
void BM_ImuSample(benchmark::State& state) {
  const Data& d = data();
  nav_fuser::NavFuser fuser(params());
  std::vector<nav_fuser::NavOutput> out;
  out.reserve(4);
  std::size_t i = 0, j = 0;
  for (auto _ : state) {
    if (i == d.imu.size()) {
      state.PauseTiming();
      fuser = nav_fuser::NavFuser(params());
      i = j = 0;
      state.ResumeTiming();
    }
    state.PauseTiming();
    while (j < d.joints.size() && d.joints[j].stamp <= d.imu[i].stamp) {
      fuser.add_joints(d.joints[j++]);
      fuser.process(&out);
    }
    out.clear();
    state.ResumeTiming();
    fuser.add_imu(d.imu[i++]);
    fuser.process(&out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_ImuSample);

// The timed part is one add_joints + process (predict + wheel update, no output).
void BM_JointSample(benchmark::State& state) {
  const Data& d = data();
  nav_fuser::NavFuser fuser(params());
  std::vector<nav_fuser::NavOutput> out;
  out.reserve(4);
  std::size_t i = 0, j = 0;
  for (auto _ : state) {
    if (j == d.joints.size()) {
      state.PauseTiming();
      fuser = nav_fuser::NavFuser(params());
      i = j = 0;
      state.ResumeTiming();
    }
    state.PauseTiming();
    while (i < d.imu.size() && d.imu[i].stamp < d.joints[j].stamp) {
      fuser.add_imu(d.imu[i++]);
      fuser.process(&out);
    }
    out.clear();
    state.ResumeTiming();
    fuser.add_joints(d.joints[j++]);
    fuser.process(&out);
    benchmark::DoNotOptimize(fuser.ekf().x().data());
  }
}
BENCHMARK(BM_JointSample);

// Whole stream without pausing: 60 s of data (12001 IMU + 6001 joint samples) per iteration.
void BM_SixtySecondsOfData(benchmark::State& state) {
  const Data& d = data();
  std::vector<nav_fuser::NavOutput> out;
  out.reserve(16);
  for (auto _ : state) {
    nav_fuser::NavFuser fuser(params());
    std::size_t j = 0;
    for (const auto& m : d.imu) {
      while (j < d.joints.size() && d.joints[j].stamp <= m.stamp) fuser.add_joints(d.joints[j++]);
      fuser.add_imu(m);
      out.clear();
      fuser.process(&out);
    }
    benchmark::DoNotOptimize(fuser.ekf().x().data());
  }
  state.counters["samples"] = static_cast<double>(d.imu.size() + d.joints.size());
}
BENCHMARK(BM_SixtySecondsOfData)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
