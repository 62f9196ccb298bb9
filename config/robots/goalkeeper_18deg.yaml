# The goalkeeper with its camera pitched up 18 deg (turning_keeper).
# Every key: config/robots/default.yaml.
name: goalkeeper_18deg
wheels: {radius_m: 0.05, separation_m: 0.4, encoder_ticks_per_rev: 4096}
imu: {rate_hz: 200, gyroscope_noise_density: 0.00017, gyroscope_random_walk: 2e-05, accelerometer_noise_density: 0.002, accelerometer_random_walk: 0.003}
joints: {left_wheel: left_wheel, right_wheel: right_wheel, kicker: kicker}
camera:
  width_px: 640
  height_px: 480
  rate_hz: 30
  intrinsics: [554, 554, 320, 240]
  distortion: [-0.05, 0.01, 0, 0, 0]
  T_kicker_camera: [0, 0.309016994375, 0.951056516295, 0.2, -1, 0, -1.11022302463e-16, 0, 1.11022302463e-16, -0.951056516295, 0.309016994375, 0.7, 0, 0, 0, 1]
ball: {radius_m: 0.11, mass_kg: 0.43}
