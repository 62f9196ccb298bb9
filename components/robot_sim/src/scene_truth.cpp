#include "msl/robot_sim/scene_truth.hpp"

namespace msl::robot_sim {

RobotTruth robot_truth(const scene::SceneSimulator& scene, TimeNs t) {
  const scene::RobotTruth s = scene.robot(t);
  RobotTruth r;
  r.t = t;
  r.pose = s.pose;
  r.v_mps = s.v_mps;
  r.omega_radps = s.omega_radps;
  r.accel_mps2 = s.accel_mps2;
  r.kicker_rad = s.kicker_rad;
  r.left_wheel_rad = s.left_wheel_rad;
  r.right_wheel_rad = s.right_wheel_rad;
  return r;
}

TruthFunction scene_truth(std::shared_ptr<const scene::SceneSimulator> scene) {
  return [scene](TimeNs t) { return robot_truth(*scene, t); };
}

SensorParams sensor_params_from(const scene::Scenario& scenario, std::uint32_t encoder_ticks_per_rev) {
  SensorParams p;
  p.imu_rate_hz = scenario.imu.rate_hz;
  p.gyro_noise_density = scenario.imu.gyroscope_noise_density;
  p.gyro_bias_random_walk = scenario.imu.gyroscope_random_walk;
  p.accel_noise_density = scenario.imu.accelerometer_noise_density;
  p.gravity_mps2 = scenario.physics.gravity_mps2;
  p.encoder_ticks_per_rev = encoder_ticks_per_rev;
  p.seed = static_cast<std::uint32_t>(scenario.seed * 7919u + 29u);
  return p;
}

}  // namespace msl::robot_sim
