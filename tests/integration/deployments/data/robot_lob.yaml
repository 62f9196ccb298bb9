# robot.yaml's test: keeper_lob with the kick 2 s later, so a pipeline started in dependency order is up first.
name: robot_lob
robot_description: ../../../../config/robots/goalkeeper.yaml   # wheels, IMU, camera and mount, ball
seed: 11
duration_s: 4.5
field: {length_m: 22.0, width_m: 14.0, line_width_m: 0.125, runoff_m: 1.5, audience_distance_m: 3.0}
ball: {color_bgr: [0, 110, 255], initial_position_m: [-3.5, 0.6, 0.11]}
physics:
  gravity_mps2: 9.81
  drag_coefficient: 0.25
  air_density_kgpm3: 1.2
  restitution: 0.65
  bounce_friction: 0.85
  rolling_friction: 0.06
kicks:
  - {time_s: 2.3, position_m: [-3.5, 0.6, 0.11], speed_mps: 9.2, elevation_deg: 38.0, azimuth_deg: 177.0}
robot:
  initial_pose: {x_m: -10.2, y_m: 0.0, theta_deg: 0.0}
  path: []
  kicker: []
camera:
  exposure_s: 0.004
  blur_samples: 16
  noise_sigma: 2.0
distractors: []
