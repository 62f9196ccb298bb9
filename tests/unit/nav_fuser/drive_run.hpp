// Test fixture: a robot_sim drive with its own clock, fed into the nav fuser; error statistics against truth.
#pragma once

#include <cmath>
#include <deque>
#include <functional>
#include <vector>

#include "msl/nav_fuser/nav_fuser.hpp"
#include "msl/robot_sim/sensors.hpp"

namespace msl::nav_fuser::test {

inline JointSample to_sample(const robot_sim::JointReading& j) {
  return JointSample{j.t, j.left_wheel_rad, j.right_wheel_rad, j.kicker_rad};
}
inline ImuSample to_sample(const robot_sim::ImuReading& m) {
  return ImuSample{m.t, m.gyro_radps, m.accel_mps2};
}

/// Error statistics of one run.
struct RunStats {
  double max_heading_error_deg = 0.0;  ///< over every output
  double final_heading_error_deg = 0.0;
  double max_position_error_m = 0.0;
  double final_position_error_m = 0.0;
  double distance_m = 0.0;       ///< true path length
  double true_bias_radps = 0.0;  ///< gyro z bias at the end
  double estimated_bias_radps = 0.0;
  std::size_t outputs = 0;
  NavDiagnostics diagnostics;
  StateVector final_state = StateVector::Zero();
};

/// Runs `duration_s` of the drive in 10 ms chunks (joints then IMU of each chunk, in order), fusing as it
/// goes. `tamper` may edit each chunk before it is fed (inject bad samples, reorder).
inline RunStats run_drive(const robot_sim::DriveProfile& profile, const robot_sim::SensorParams& sensors,
                          const NavFuserParams& params, double duration_s,
                          const std::function<void(robot_sim::SensorBatch&)>& tamper = {},
                          NavFuser* fuser_out = nullptr) {
  robot_sim::SensorSimulator sim(profile, sensors);
  NavFuser fuser(params);
  RunStats stats;
  std::vector<NavOutput> outputs;
  std::deque<robot_sim::RobotTruth> truth_log;
  const TimeNs chunk = 10'000'000;
  const auto score = [&](const NavOutput& o) {
    // Truth at the output stamp: the IMU samples' truth was logged in order.
    while (!truth_log.empty() && truth_log.front().t < o.stamp) truth_log.pop_front();
    if (truth_log.empty() || truth_log.front().t != o.stamp) return;
    const robot_sim::RobotTruth& t = truth_log.front();
    const double dth = std::abs(wrap_angle(o.state(kTheta) - t.pose.theta_rad)) * 180.0 / M_PI;
    const double dp = std::hypot(o.state(kX) - t.pose.x_m, o.state(kY) - t.pose.y_m);
    stats.max_heading_error_deg = std::max(stats.max_heading_error_deg, dth);
    stats.max_position_error_m = std::max(stats.max_position_error_m, dp);
    stats.final_heading_error_deg = dth;
    stats.final_position_error_m = dp;
    stats.distance_m = t.distance_m;
    ++stats.outputs;
  };
  for (TimeNs t = 0; t <= from_seconds(duration_s); t += chunk) {
    robot_sim::SensorBatch batch;
    sim.advance_to(t, &batch);
    truth_log.insert(truth_log.end(), batch.truth.begin(), batch.truth.end());
    if (tamper) tamper(batch);
    for (const auto& j : batch.joints) fuser.add_joints(to_sample(j));
    for (const auto& m : batch.imu) fuser.add_imu(to_sample(m));
    outputs.clear();
    fuser.process(&outputs);
    for (const NavOutput& o : outputs) score(o);
  }
  outputs.clear();
  fuser.flush(&outputs);
  for (const NavOutput& o : outputs) score(o);
  stats.true_bias_radps = sim.gyro_bias().z();
  stats.estimated_bias_radps = fuser.ekf().x()(kGyroBias);
  stats.diagnostics = fuser.diagnostics();
  stats.final_state = fuser.ekf().x();
  if (fuser_out) *fuser_out = fuser;
  return stats;
}

/// Fuser parameters matching a drive profile's initial pose and the sensor model.
inline NavFuserParams params_for(const robot_sim::DriveProfile& profile,
                                 const robot_sim::SensorParams& sensors) {
  NavFuserParams p;
  p.initial.x_m = profile.initial.x_m;
  p.initial.y_m = profile.initial.y_m;
  p.initial.theta_rad = profile.initial.theta_rad;
  p.wheels.encoder_ticks_per_rev = sensors.encoder_ticks_per_rev;
  p.gyro.noise_density = sensors.gyro_noise_density;
  return p;
}

}  // namespace msl::nav_fuser::test
