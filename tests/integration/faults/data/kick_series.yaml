# The keeper-lob kick repeated every 4.5 s (6 flights in 25 s) from slightly different places: a sim that keeps
# kicking, so a component killed during one flight can be judged on the flights after it (kill_components.sh).
name: kick_series
robot_description: ../../../../config/robots/goalkeeper.yaml
seed: 17
duration_s: 25.5
field: {length_m: 22.0, width_m: 14.0, line_width_m: 0.125, runoff_m: 1.5, audience_distance_m: 3.0}
ball: {color_bgr: [0, 110, 255], initial_position_m: [-3.5, 0.6, 0.11]}
physics:
  gravity_mps2: 9.81
  drag_coefficient: 0.25
  air_density_kgpm3: 1.2
  restitution: 0.35   # bounces die out well before the next kick (a kick of a bouncing ball is no new flight)
  bounce_friction: 0.85
  rolling_friction: 0.06
kicks:
  - {time_s: 0.3, position_m: [-3.5, 0.6, 0.11], speed_mps: 9.2, elevation_deg: 38.0, azimuth_deg: 177.0}
  - {time_s: 4.8, position_m: [-3.6, -0.4, 0.11], speed_mps: 9.0, elevation_deg: 40.0, azimuth_deg: 182.0}
  - {time_s: 9.3, position_m: [-3.4, 1.0, 0.11], speed_mps: 9.3, elevation_deg: 37.0, azimuth_deg: 174.0}
  - {time_s: 13.8, position_m: [-3.5, 0.2, 0.11], speed_mps: 9.1, elevation_deg: 39.0, azimuth_deg: 179.0}
  - {time_s: 18.3, position_m: [-3.7, -0.8, 0.11], speed_mps: 9.4, elevation_deg: 36.0, azimuth_deg: 184.0}
  - {time_s: 22.8, position_m: [-3.5, 0.6, 0.11], speed_mps: 9.2, elevation_deg: 38.0, azimuth_deg: 177.0}
robot:
  initial_pose: {x_m: -10.2, y_m: 0.0, theta_deg: 0.0}
  path: []
  kicker: []
camera:
  exposure_s: 0.004
  blur_samples: 16
  noise_sigma: 2.0
distractors: []
