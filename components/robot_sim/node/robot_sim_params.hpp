// Parameters of the robot_sim process (config/robot_sim.yaml), declared once for the YAML loader. DDS-free.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "msl/common/params.hpp"

namespace msl::robot_sim {

struct RobotSimNodeParams {
  std::string source =
      "scenario";  ///< scenario (config/scenarios/*.yaml) | dataset (folder) | drive (built-in)
  std::string scenario_path = "config/scenarios/moving_lob.yaml";  ///< the file the synthetic camera renders
  std::string dataset_path;  ///< dataset folder (DATASET.md) for source = dataset
  bool dataset_rebase =
      true;  ///< stamps = time_zero_ns + (t - epoch), epoch = first cam0 stamp; else as written
  std::int64_t time_zero_ns = 0;   ///< deployment-wide scenario time zero [ns, wall clock]; 0 = now at start
  double time_zero_delay_s = 0.0;  ///< added to time_zero_ns (launch time + start-up margin) [s]
  double duration_s = 0.0;  ///< stop after this much scenario time [s]; 0 = until stopped (dataset: its end)
  double joint_rate_hz = 100.0;                ///< /robot/joint_states rate [Hz]
  double imu_rate_hz = 0.0;                    ///< /robot/imu rate [Hz]; 0 = the scenario's (200 Hz default)
  double ball_truth_rate_hz = 100.0;           ///< /sim/ball_truth and /sim/robot_truth rate [Hz]; 0 = off
  std::uint32_t encoder_ticks_per_rev = 4096;  ///< encoder quantisation; 0 = continuous
  double wheel_angle_noise_rad = 0.0;          ///< white noise on wheel angles [rad]
  std::vector<double> gyro_bias_radps{0.0, 0.0, 0.005};  ///< constant gyro bias x y z [rad/s]
  std::vector<double> accel_bias_mps2{0.0, 0.0, 0.0};    ///< constant accelerometer bias [m/s^2]
  std::int64_t seed = 0;                                 ///< noise seed; 0 = derived from the scenario seed
  std::string left_wheel_joint = "left_wheel";
  std::string right_wheel_joint = "right_wheel";
  std::string kicker_joint = "kicker";
  std::string base_frame = "base_link";  ///< frame_id of joints and IMU
  std::string world_frame = "world";     ///< frame_id of the ground truth
  /// Injected sensor faults (tests): "KIND START_S DURATION_S [VALUE]" on the scenario timeline; KIND
  /// imu_stall (no IMU sample in the window) | joint_time_jump (joint stamps in the window VALUE s off).
  std::vector<std::string> faults;
};

/// The fault kinds robot_sim injects.
inline const std::vector<std::string>& robot_sim_fault_kinds() {
  static const std::vector<std::string> kinds{"imu_stall", "joint_time_jump"};
  return kinds;
}

void declare_parameters(params::ParameterSet& set, RobotSimNodeParams* p);

}  // namespace msl::robot_sim
