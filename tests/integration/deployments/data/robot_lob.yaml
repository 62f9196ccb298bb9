# robot.yaml's test: keeper_lob with the kick 2 s later, so a pipeline started in dependency order is up first.
name: robot_lob
seed: 11
duration_s: 4.5
field: {length_m: 22.0, width_m: 14.0, line_width_m: 0.125, runoff_m: 1.5, audience_distance_m: 3.0}
ball: {radius_m: 0.11, color_bgr: [0, 110, 255], initial_position_m: [-3.5, 0.6, 0.11]}
physics:
  gravity_mps2: 9.81
  drag_coefficient: 0.25
  air_density_kgpm3: 1.2
  ball_mass_kg: 0.43
  restitution: 0.65
  bounce_friction: 0.85
  rolling_friction: 0.06
kicks:
  - {time_s: 2.3, position_m: [-3.5, 0.6, 0.11], speed_mps: 9.2, elevation_deg: 38.0, azimuth_deg: 177.0}
robot:
  initial_pose: {x_m: -10.2, y_m: 0.0, theta_deg: 0.0}
  wheel_radius_m: 0.05
  wheel_separation_m: 0.4
  path: []
  kicker: []
camera:
  width_px: 640
  height_px: 480
  rate_hz: 30
  intrinsics: [554.0, 554.0, 320.0, 240.0]
  distortion: [-0.05, 0.01, 0.0, 0.0, 0.0]
  position_in_kicker_m: [0.2, 0.0, 0.7]
  yaw_deg: 0.0
  pitch_deg: 20.0
  exposure_s: 0.004
  blur_samples: 16
  noise_sigma: 2.0
imu: {rate_hz: 200, gyroscope_noise_density: 1.7e-4, accelerometer_noise_density: 2.0e-3}
distractors: []
