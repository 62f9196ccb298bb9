# msl_nav_fuser: planar EKF (x, y, theta, v, omega, gyro bias) fusing wheel odometry and the gyro; publishes /odom
# and /tf (world -> base_link -> kicker -> camera) at the IMU rate. Same keys and defaults as
# components/nav_fuser/include/msl/nav_fuser/params.hpp and node/nav_fuser_params.hpp (`msl_nav_fuser --help`).
robot: ""                    # a robot description (config/robots/*.yaml) or dataset folder: wheels, gyro noise,
                             # joint names, camera mount and start pose from it instead of the keys below
wheels:
  radius_m: 0.05
  separation_m: 0.40
  encoder_ticks_per_rev: 4096
  angle_noise_rad: 0.0002
  slip_noise_fraction: 0.002
  yaw_rate_scale_sigma: 0.02
  max_gap_s: 0.2
  rest_window_s: 0.25        # both wheels within a tick this long: standing still (zero speed and yaw rate)
  rest_rate_sigma_radps: 1.0e-4
  rest_speed_sigma_mps: 1.0e-3
  rest_heading_sigma_rad: 1.0e-4
gyro:
  noise_density: 1.7e-4      # rad/s/sqrt(Hz)
  bias_random_walk: 2.0e-5   # rad/s^2/sqrt(Hz)
  initial_bias_radps: 0.0
  initial_bias_sigma_radps: 0.02
  max_gap_s: 0.1
process:
  accel_sigma_mps2: 0.5
  yaw_accel_sigma_radps2: 1.0
initial:
  x_m: 0.0
  y_m: 0.0
  theta_rad: 0.0
  sigma_xy_m: 0.01
  sigma_theta_rad: 0.005
  sigma_v_mps: 0.1
  sigma_omega_radps: 0.1
gating:
  wheel_chi2: 13.82          # 2 dof, 99.9 %: wheel slip
  gyro_chi2: 10000.0         # glitches only
  max_consecutive_wheel_rejections: 100
  max_consecutive_gyro_rejections: 50
input:
  fusion_delay_s: 0.015      # reorder window: fused once both topics reached a stamp, at the latest after this
  max_age_s: 0.5
  max_forward_jump_s: 1.0
  time_jump_accept_count: 5
  max_buffered: 256
camera:
  # camera optical frame -> kicker, row-major 4x4 (EuRoC T_BS); the default robot's: 0.2 m forward, 0.7 m up,
  # pitched up 12 deg (config/robots/default.yaml)
  T_kicker_camera: [0.0, 0.20791169081775934, 0.97814760073380569, 0.2,
                    -1.0, 0.0, 0.0, 0.0,
                    0.0, -0.97814760073380569, 0.20791169081775934, 0.7,
                    0.0, 0.0, 0.0, 1.0]
  history_capacity: 512
  history_max_gap_s: 0.1
  history_max_extrapolation_s: 0.02
frames: {world: world, base: base_link, kicker: kicker, camera: camera}
joints: {left_wheel: left_wheel, right_wheel: right_wheel, kicker: kicker}
publish_tf: true
publish_odom: true
