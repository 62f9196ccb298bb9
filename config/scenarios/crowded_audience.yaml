# A lob in front of a crowded audience: one person in seven wears an orange or red shirt (>= 8 false ball
# candidates per frame), recorded stamps jittered +-1 ms and 1 % of the frames dropped by the camera.
name: crowded_audience
robot_description: ../robots/low_camera.yaml   # wheels, IMU, camera and mount, ball
seed: 61
duration_s: 2.6
field: {audience_block_m: 0.3, audience_ball_colour_fraction: 0.15}
ball: {color_bgr: [0, 110, 255], initial_position_m: [-3.0, 1.5, 0.11]}
physics: {gravity_mps2: 9.81, drag_coefficient: 0.25, restitution: 0.65, rolling_friction: 0.06}
kicks:
  - {time_s: 0.5, position_m: [-3.0, 1.5, 0.11], speed_mps: 9.5, elevation_deg: 30.0, azimuth_deg: 194.7}
robot:
  initial_pose: {x_m: -10.3, y_m: 0.4, theta_deg: 0.0}
camera:
  exposure_s: 0.005
  noise_sigma: 3.0
  stamp_jitter_s: 0.001
  drop_fraction: 0.01
