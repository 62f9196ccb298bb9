# A referee crosses in front of the keeper mid-flight and hides the ball for 6 frames: the track coasts on
# its prediction and takes the ball back under the same id.
name: occluded_ball
robot_description: ../robots/goalkeeper.yaml   # wheels, IMU, camera and mount, ball
seed: 71
duration_s: 2.5
ball: {color_bgr: [0, 110, 255], initial_position_m: [-3.5, 0.6, 0.11]}
physics: {gravity_mps2: 9.81, drag_coefficient: 0.25, restitution: 0.65, rolling_friction: 0.06}
kicks:
  - {time_s: 0.3, position_m: [-3.5, 0.6, 0.11], speed_mps: 9.2, elevation_deg: 38.0, azimuth_deg: 177.0}
robot:
  initial_pose: {x_m: -10.2, y_m: 0.0, theta_deg: 0.0}
camera:
  exposure_s: 0.004
  noise_sigma: 2.0
distractors:
  # 0.5 m wide, 1.8 m tall, crossing the line of sight at 3.1 m/s about 0.45 s after the kick.
  - {name: referee, shape: box, size_m: [0.4, 0.35, 1.8], position_m: [-8.0, 0.475, 0.9], color_bgr: [40, 40, 45],
     amplitude_m: [0.0, 2.0, 0.0], frequency_hz: 0.25, phase_deg: -67.5}
