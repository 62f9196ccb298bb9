# Lob while the robot drives forward, turns, and rotates its upper body towards the ball.
name: moving_lob
robot_description: ../robots/default.yaml   # wheels, IMU, camera and mount, ball
seed: 22
duration_s: 3.0
ball: {color_bgr: [0, 110, 255], initial_position_m: [-3.0, -2.5, 0.11]}
physics: {gravity_mps2: 9.81, drag_coefficient: 0.25, restitution: 0.65, rolling_friction: 0.06}
kicks:
  - {time_s: 0.5, position_m: [-3.0, -2.5, 0.11], speed_mps: 9.5, elevation_deg: 30.0, azimuth_deg: 160.0}
robot:
  initial_pose: {x_m: -10.0, y_m: 0.5, theta_deg: -10.0}
  ramp_s: 0.25
  path:
    - {duration_s: 0.4, v_mps: 0.0, omega_dps: 0.0}
    - {duration_s: 1.2, v_mps: 0.8, omega_dps: -15.0}
    - {duration_s: 0.8, v_mps: 0.4, omega_dps: 10.0}
  kicker:
    - {time_s: 0.6, angle_deg: 0.0}
    - {time_s: 1.4, angle_deg: -20.0}
    - {time_s: 2.4, angle_deg: -5.0}
camera:
  exposure_s: 0.004
  noise_sigma: 2.0
