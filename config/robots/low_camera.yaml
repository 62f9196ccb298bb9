# A robot with its camera 0.45 m up, pitched up 12 deg, and the independent simulator's lens (560 px focal length,
# stronger distortion): crowded_audience, high_lob_far.
# Every key: config/robots/default.yaml.
name: low_camera
wheels: {radius_m: 0.05, separation_m: 0.4, encoder_ticks_per_rev: 4096}
imu: {rate_hz: 200, gyroscope_noise_density: 0.00017, gyroscope_random_walk: 2e-05, accelerometer_noise_density: 0.002, accelerometer_random_walk: 0.003}
joints: {left_wheel: left_wheel, right_wheel: right_wheel, kicker: kicker}
camera:
  width_px: 640
  height_px: 480
  rate_hz: 30
  intrinsics: [560, 560, 322, 238]
  distortion: [-0.12, 0.03, 0.0005, -0.0003, 0]
  T_kicker_camera: [0, 0.207911690818, 0.978147600734, 0.15, -1, 0, 0, 0, 0, -0.978147600734, 0.207911690818, 0.45, 0, 0, 0, 1]
ball: {radius_m: 0.11, mass_kg: 0.43}
