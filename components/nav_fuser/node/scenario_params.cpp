#include "scenario_params.hpp"

namespace msl::nav_fuser {

void apply_scenario(const scene::Scenario& s, NavFuserParams* p) {
  p->initial.x_m = s.robot.initial_pose.x_m;
  p->initial.y_m = s.robot.initial_pose.y_m;
  p->initial.theta_rad = s.robot.initial_pose.theta_rad;
  p->wheels.radius_m = s.robot.wheel_radius_m;
  p->wheels.separation_m = s.robot.wheel_separation_m;
  p->gyro.noise_density = s.imu.gyroscope_noise_density;
  p->gyro.bias_random_walk = s.imu.gyroscope_random_walk;
  const geometry::Pose3 T = s.kicker_camera_pose();
  const Eigen::Matrix3d R = T.rotation.toRotationMatrix();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p->camera.T_kicker_camera[r * 4 + c] = R(r, c);
    p->camera.T_kicker_camera[r * 4 + 3] = T.translation(r);
  }
  p->camera.T_kicker_camera[12] = p->camera.T_kicker_camera[13] = p->camera.T_kicker_camera[14] = 0.0;
  p->camera.T_kicker_camera[15] = 1.0;
}

}  // namespace msl::nav_fuser
