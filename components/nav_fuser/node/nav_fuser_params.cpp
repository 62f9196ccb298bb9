#include "nav_fuser_params.hpp"

#include <algorithm>

namespace msl::nav_fuser {

void declare_parameters(params::ParameterSet& s, NavFuserNodeParams* p) {
  NavFuserParams& c = p->core;
  s.declare("wheels.radius_m", &c.wheels.radius_m, "wheel radius [m]").range(0.005, 1.0);
  s.declare("wheels.separation_m", &c.wheels.separation_m, "wheel separation [m]").range(0.05, 3.0);
  s.declare("wheels.encoder_ticks_per_rev", &c.wheels.encoder_ticks_per_rev,
            "encoder ticks per turn; 0 = continuous")
      .range(0, 1e7);
  s.declare("wheels.angle_noise_rad", &c.wheels.angle_noise_rad, "white noise per wheel angle [rad]")
      .range(0, 1);
  s.declare("wheels.slip_noise_fraction", &c.wheels.slip_noise_fraction,
            "increment sigma as a fraction of it")
      .range(0, 1);
  s.declare("wheels.yaw_rate_scale_sigma", &c.wheels.yaw_rate_scale_sigma,
            "extra wheel yaw-rate sigma as a fraction of it")
      .range(0, 1);
  s.declare("wheels.max_gap_s", &c.wheels.max_gap_s, "longer joint intervals only re-anchor [s]")
      .range(0.001, 10);
  s.declare("wheels.rest_window_s", &c.wheels.rest_window_s,
            "wheels this long within a tick: standing still, zero speed and yaw rate fused; 0 = never [s]")
      .range(0, 10);
  s.declare("wheels.rest_rate_sigma_radps", &c.wheels.rest_rate_sigma_radps,
            "sigma of the zero yaw rate while standing still [rad/s]")
      .range(1e-7, 1);
  s.declare("wheels.rest_speed_sigma_mps", &c.wheels.rest_speed_sigma_mps,
            "sigma of the zero speed while standing still [m/s]")
      .range(1e-6, 1);
  s.declare("wheels.rest_heading_sigma_rad", &c.wheels.rest_heading_sigma_rad,
            "sigma of the heading held while standing still [rad]")
      .range(1e-7, 1);
  s.declare("gyro.noise_density", &c.gyro.noise_density, "gyro white noise [rad/s/sqrt(Hz)]").range(1e-7, 1);
  s.declare("gyro.bias_random_walk", &c.gyro.bias_random_walk, "gyro bias random walk [rad/s^2/sqrt(Hz)]")
      .range(0, 1);
  s.declare("gyro.initial_bias_radps", &c.gyro.initial_bias_radps, "gyro z bias at start [rad/s]")
      .range(-1, 1);
  s.declare("gyro.initial_bias_sigma_radps", &c.gyro.initial_bias_sigma_radps, "initial bias sigma [rad/s]")
      .range(1e-6, 1);
  s.declare("gyro.max_gap_s", &c.gyro.max_gap_s, "clamp of the gyro interval used for its noise [s]")
      .range(1e-4, 10);
  s.declare("process.accel_sigma_mps2", &c.process.accel_sigma_mps2, "forward acceleration PSD sqrt")
      .range(1e-3, 100);
  s.declare("process.yaw_accel_sigma_radps2", &c.process.yaw_accel_sigma_radps2, "yaw acceleration PSD sqrt")
      .range(1e-3, 100);
  s.declare("initial.x_m", &c.initial.x_m, "initial base_link x in world [m]").range(-100, 100);
  s.declare("initial.y_m", &c.initial.y_m, "initial base_link y in world [m]").range(-100, 100);
  s.declare("initial.theta_rad", &c.initial.theta_rad, "initial heading [rad]").range(-7, 7);
  s.declare("initial.sigma_xy_m", &c.initial.sigma_xy_m, "initial position sigma [m]").range(1e-6, 100);
  s.declare("initial.sigma_theta_rad", &c.initial.sigma_theta_rad, "initial heading sigma [rad]")
      .range(1e-6, 4);
  s.declare("initial.sigma_v_mps", &c.initial.sigma_v_mps, "initial speed sigma [m/s]").range(1e-6, 10);
  s.declare("initial.sigma_omega_radps", &c.initial.sigma_omega_radps, "initial yaw rate sigma [rad/s]")
      .range(1e-6, 10);
  s.declare("gating.wheel_chi2", &c.gating.wheel_chi2, "2-dof Mahalanobis^2 gate of wheel odometry")
      .range(0.1, 1e30);
  s.declare("gating.gyro_chi2", &c.gating.gyro_chi2, "1-dof Mahalanobis^2 gate of the gyro").range(0.1, 1e30);
  s.declare("gating.max_consecutive_wheel_rejections", &c.gating.max_consecutive_wheel_rejections,
            "then one wheel sample is fused ungated")
      .range(1, 1e6);
  s.declare("gating.max_consecutive_gyro_rejections", &c.gating.max_consecutive_gyro_rejections,
            "then one gyro sample is fused ungated")
      .range(1, 1e6);
  s.declare("input.fusion_delay_s", &c.input.fusion_delay_s, "reorder window = output lag [s]").range(0, 1);
  s.declare("input.max_age_s", &c.input.max_age_s, "older than newest by more: stale [s]").range(0.001, 100);
  s.declare("input.max_forward_jump_s", &c.input.max_forward_jump_s, "further ahead: time jump [s]")
      .range(0.001, 1e6);
  s.declare("input.time_jump_accept_count", &c.input.time_jump_accept_count,
            "consecutive jumped samples that start a new timeline")
      .range(1, 1e6);
  s.declare("input.max_buffered", &c.input.max_buffered, "pending samples kept").range(1, 1e6);
  p->T_kicker_camera.assign(c.camera.T_kicker_camera.begin(), c.camera.T_kicker_camera.end());
  s.declare("camera.T_kicker_camera", &p->T_kicker_camera,
            "camera optical frame -> kicker, row-major 4x4 (EuRoC T_BS)")
      .size(16);
  s.declare("camera.history_capacity", &c.camera.history_capacity, "camera poses kept").range(2, 1e6);
  s.declare("camera.history_max_gap_s", &c.camera.history_max_gap_s, "max bracket of an interpolation [s]")
      .range(1e-4, 10);
  s.declare("camera.history_max_extrapolation_s", &c.camera.history_max_extrapolation_s,
            "max extrapolation beyond the newest pose [s]")
      .range(0, 10);
  s.declare("frames.world", &p->frames.world, "world frame id");
  s.declare("frames.base", &p->frames.base, "robot base frame id");
  s.declare("frames.kicker", &p->frames.kicker, "upper body frame id");
  s.declare("frames.camera", &p->frames.camera, "aerial camera optical frame id");
  s.declare("joints.left_wheel", &p->joints.left_wheel, "JointState name of the left wheel");
  s.declare("joints.right_wheel", &p->joints.right_wheel, "JointState name of the right wheel");
  s.declare("joints.kicker", &p->joints.kicker, "JointState name of the upper-body joint");
  s.declare(
      "robot", &p->robot,
      "robot description (config/robots/*.yaml) or dataset folder: wheels, gyro noise, joint names, camera "
      "mount and start pose from it ('' = the keys of this file)");
  s.declare("publish_tf", &p->publish_tf, "publish /tf");
  s.declare("publish_odom", &p->publish_odom, "publish /odom");
}

void finalize(NavFuserNodeParams* p) {
  if (p->T_kicker_camera.size() == 16)
    std::copy(p->T_kicker_camera.begin(), p->T_kicker_camera.end(), p->core.camera.T_kicker_camera.begin());
  if (!p->robot.empty()) apply_robot(robot_description::load_robot_description(p->robot), p);
}

void apply_robot(const robot_description::RobotDescription& r, NavFuserNodeParams* p) {
  NavFuserParams& c = p->core;
  c.wheels.radius_m = r.wheels.radius_m;
  c.wheels.separation_m = r.wheels.separation_m;
  c.wheels.encoder_ticks_per_rev = r.wheels.encoder_ticks_per_rev;
  c.gyro.noise_density = r.imu.gyroscope_noise_density;
  c.gyro.bias_random_walk = r.imu.gyroscope_random_walk;
  p->joints.left_wheel = r.joints.left_wheel;
  p->joints.right_wheel = r.joints.right_wheel;
  p->joints.kicker = r.joints.kicker;
  c.camera.T_kicker_camera = r.camera.T_kicker_camera;
  if (r.start) {
    c.initial.x_m = r.start->x_m;
    c.initial.y_m = r.start->y_m;
    c.initial.theta_rad = r.start->theta_rad;
  }
}

}  // namespace msl::nav_fuser
