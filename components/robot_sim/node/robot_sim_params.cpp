#include "robot_sim_params.hpp"

namespace msl::robot_sim {

void declare_parameters(params::ParameterSet& s, RobotSimNodeParams* p) {
  s.declare("source", &p->source, "scenario | dataset | drive").choices({"scenario", "dataset", "drive"});
  s.declare("scenario_path", &p->scenario_path, "scenario YAML (same file as the synthetic camera)");
  s.declare("dataset_path", &p->dataset_path, "dataset folder (joints0, imu0) for source = dataset");
  s.declare("dataset_rebase", &p->dataset_rebase, "restamp dataset samples onto time_zero_ns");
  s.declare("time_zero_delay_s", &p->time_zero_delay_s,
            "added to time_zero_ns (launch time + start-up margin) [s]")
      .range(0, 3600);
  s.declare("time_zero_ns", &p->time_zero_ns, "scenario time zero, wall clock ns; 0 = now at start")
      .range(0, 9.2e18);
  s.declare("duration_s", &p->duration_s, "scenario seconds to play; 0 = until stopped").range(0, 1e6);
  s.declare("joint_rate_hz", &p->joint_rate_hz, "joint state rate [Hz]").range(1, 2000);
  s.declare("imu_rate_hz", &p->imu_rate_hz, "IMU rate [Hz]; 0 = scenario's").range(0, 4000);
  s.declare("ball_truth_rate_hz", &p->ball_truth_rate_hz, "ground truth rate [Hz]; 0 = off").range(0, 2000);
  s.declare("encoder_ticks_per_rev", &p->encoder_ticks_per_rev, "encoder ticks per turn; 0 = continuous")
      .range(0, 1e7);
  s.declare("wheel_angle_noise_rad", &p->wheel_angle_noise_rad, "white noise on wheel angles [rad]")
      .range(0, 1);
  s.declare("gyro_bias_radps", &p->gyro_bias_radps, "gyro bias x y z [rad/s]").size(3).range(-1, 1);
  s.declare("accel_bias_mps2", &p->accel_bias_mps2, "accelerometer bias x y z [m/s^2]").size(3).range(-5, 5);
  s.declare("seed", &p->seed, "noise seed; 0 = from the scenario").range(0, 4e9);
  s.declare("joints.left_wheel", &p->left_wheel_joint, "JointState name of the left wheel");
  s.declare("joints.right_wheel", &p->right_wheel_joint, "JointState name of the right wheel");
  s.declare("joints.kicker", &p->kicker_joint, "JointState name of the upper-body joint");
  s.declare("frames.base", &p->base_frame, "frame_id of joints and IMU");
  s.declare("frames.world", &p->world_frame, "frame_id of ground truth");
  s.declare(
      "faults", &p->faults,
      "injected sensor faults (tests): 'KIND START_S DURATION_S [VALUE]' on the scenario timeline; KIND "
      "imu_stall (no IMU sample) | joint_time_jump (joint stamps VALUE s off)");
}

}  // namespace msl::robot_sim
