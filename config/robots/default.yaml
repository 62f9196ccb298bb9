# The robot description (components/robot_description): what the nav fuser, msl-eval and msl-export know
# about the hardware. Every key optional; the defaults below are the in-code ones and the robot of the default
# sim scenario (config/scenarios/moving_lob.yaml). Give a robot to a node with `--set robot=FILE` (a dataset
# folder works too: its cam0/joints0/imu0 sensor.yaml and robot.yaml are the same description).
# `msl_scene_export SCENARIO --robot-description FILE` writes the robot of a scenario in this form.
name: default
wheels:
  radius_m: 0.05
  separation_m: 0.4
  encoder_ticks_per_rev: 4096        # 0 = continuous angles
imu:                                 # base_link frame
  rate_hz: 200
  gyroscope_noise_density: 1.7e-4    # rad/s/sqrt(Hz)
  gyroscope_random_walk: 2.0e-5      # rad/s^2/sqrt(Hz)
  accelerometer_noise_density: 2.0e-3
  accelerometer_random_walk: 3.0e-3
joints: {left_wheel: left_wheel, right_wheel: right_wheel, kicker: kicker}   # sensor_msgs/JointState names
camera:
  width_px: 640
  height_px: 480
  rate_hz: 30
  intrinsics: [554, 554, 320, 240]   # fx fy cx cy [px]
  distortion: [-0.05, 0.01, 0, 0, 0] # k1 k2 p1 p2 k3 (plumb_bob)
  # optical frame -> kicker, row-major 4x4 (EuRoC T_BS): 0.2 m forward, 0.7 m up, pitched up 12 deg
  T_kicker_camera: [0, 0.207911690818, 0.978147600734, 0.2,
                    -1, 0, 0, 0,
                    0, -0.978147600734, 0.207911690818, 0.7,
                    0, 0, 0, 1]
ball: {radius_m: 0.11, mass_kg: 0.43}
# start: {x_m: 0, y_m: 0, theta_rad: 0}   # where it starts in the world (scenarios and datasets give one)
