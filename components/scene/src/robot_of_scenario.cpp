#include "msl/scene/robot_of_scenario.hpp"

namespace msl::scene {

robot_description::RobotDescription robot_description(const Scenario& s,
                                                      std::uint32_t encoder_ticks_per_rev) {
  robot_description::RobotDescription r;
  r.name = s.name;
  r.wheels.radius_m = s.robot.wheel_radius_m;
  r.wheels.separation_m = s.robot.wheel_separation_m;
  r.wheels.encoder_ticks_per_rev = encoder_ticks_per_rev;
  r.imu.rate_hz = s.imu.rate_hz;
  r.imu.gyroscope_noise_density = s.imu.gyroscope_noise_density;
  r.imu.gyroscope_random_walk = s.imu.gyroscope_random_walk;
  r.imu.accelerometer_noise_density = s.imu.accelerometer_noise_density;
  r.imu.accelerometer_random_walk = s.imu.accelerometer_random_walk;
  const auto& k = s.camera.intrinsics;
  const auto& d = s.camera.distortion;
  r.camera.width_px = k.width_px;
  r.camera.height_px = k.height_px;
  r.camera.rate_hz = s.camera.rate_hz;
  r.camera.intrinsics = {k.fx_px, k.fy_px, k.cx_px, k.cy_px};
  r.camera.distortion = {d.k1, d.k2, d.p1, d.p2, d.k3};
  r.camera.T_kicker_camera = geometry::row_major_of(s.kicker_camera_pose());
  r.ball.radius_m = s.ball.radius_m;
  r.ball.mass_kg = s.physics.ball_mass_kg;
  r.start = robot_description::StartPose{s.robot.initial_pose.x_m, s.robot.initial_pose.y_m,
                                         s.robot.initial_pose.theta_rad};
  return r;
}

}  // namespace msl::scene
