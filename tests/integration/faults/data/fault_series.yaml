# Six lobs across the goalkeeper's view, every 4.5 s: each stays in the image from the kick to the landing
# (about 1.1 s), so a sensor fault in the middle of a flight leaves frames to recover on (sensor_faults.sh).
name: fault_series
robot_description: ../../../../config/robots/goalkeeper.yaml
seed: 17
duration_s: 25.5
field: {length_m: 22.0, width_m: 14.0, line_width_m: 0.125, runoff_m: 1.5, audience_distance_m: 3.0}
ball: {color_bgr: [0, 110, 255], initial_position_m: [-2.5, 3.0, 0.11]}
physics:
  gravity_mps2: 9.81
  drag_coefficient: 0.25
  air_density_kgpm3: 1.2
  restitution: 0.35   # bounces die out well before the next kick (a kick of a bouncing ball is no new flight)
  bounce_friction: 0.85
  rolling_friction: 0.06
kicks:
  - {time_s: 0.3, position_m: [-2.5, 3.0, 0.11], speed_mps: 8.0, elevation_deg: 45.0, azimuth_deg: -95.0}
  - {time_s: 4.8, position_m: [-2.3, -3.0, 0.11], speed_mps: 8.2, elevation_deg: 44.0, azimuth_deg: 93.0}
  - {time_s: 9.3, position_m: [-2.6, 2.8, 0.11], speed_mps: 7.8, elevation_deg: 46.0, azimuth_deg: -97.0}
  - {time_s: 13.8, position_m: [-2.4, -2.9, 0.11], speed_mps: 8.1, elevation_deg: 45.0, azimuth_deg: 96.0}
  - {time_s: 18.3, position_m: [-2.5, 3.1, 0.11], speed_mps: 8.0, elevation_deg: 43.0, azimuth_deg: -94.0}
  - {time_s: 22.8, position_m: [-2.3, -3.1, 0.11], speed_mps: 7.9, elevation_deg: 45.0, azimuth_deg: 95.0}
robot:
  initial_pose: {x_m: -10.2, y_m: 0.0, theta_deg: 0.0}
  path: []
  kicker: []
camera:
  exposure_s: 0.004
  blur_samples: 16
  noise_sigma: 2.0
distractors: []
