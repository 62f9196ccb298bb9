# msl_robot_sim: robot sensors on the scenario timeline (see components/robot_sim/node/robot_sim_params.hpp,
# `msl_robot_sim --help`). Every process of one deployment must get the same time_zero_ns (the launcher sets it).
source: scenario                               # scenario | dataset | drive
scenario_path: config/scenarios/moving_lob.yaml  # the file the synthetic camera renders
dataset_path: ""
dataset_rebase: true                           # stamps = time_zero_ns + (t - first cam0 stamp)
time_zero_ns: 0                                # 0 = now at start
duration_s: 0.0                                # 0 = until stopped
joint_rate_hz: 100.0
imu_rate_hz: 0.0                               # 0 = the scenario's imu.rate_hz (200)
ball_truth_rate_hz: 100.0
encoder_ticks_per_rev: 4096
wheel_angle_noise_rad: 0.0
gyro_bias_radps: [0.0, 0.0, 0.005]
accel_bias_mps2: [0.0, 0.0, 0.0]
seed: 0
joints: {left_wheel: left_wheel, right_wheel: right_wheel, kicker: kicker}
frames: {base: base_link, world: world}
faults: []                                     # injected sensor faults (tests): "KIND START_S DURATION_S [VALUE]",
                                               # imu_stall | joint_time_jump (VALUE s), e.g. ["imu_stall 5.5 0.5"]
