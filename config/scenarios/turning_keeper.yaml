# The keeper turns in place at up to 1.2 rad/s while an opponent's lob flies towards it: static audience
# clutter sweeps across the image, and the camera pose at each image stamp must be right to a few mrad.
name: turning_keeper
robot_description: ../robots/goalkeeper_18deg.yaml   # wheels, IMU, camera and mount, ball
seed: 51
duration_s: 2.6
ball: {color_bgr: [0, 110, 255], initial_position_m: [-3.5, -1.5, 0.11]}
physics: {gravity_mps2: 9.81, drag_coefficient: 0.3, restitution: 0.65, rolling_friction: 0.06}
kicks:
  - {time_s: 0.4, position_m: [-3.5, -1.5, 0.11], speed_mps: 9.3, elevation_deg: 36.0, azimuth_deg: 168.0}
robot:
  initial_pose: {x_m: -10.2, y_m: 0.3, theta_deg: -40.0}
  ramp_s: 0.15
  path:
    - {duration_s: 0.3, v_mps: 0.0, omega_dps: 0.0}
    - {duration_s: 0.45, v_mps: 0.0, omega_dps: 69.0}
    - {duration_s: 0.5, v_mps: 0.0, omega_dps: -30.0}
camera:
  exposure_s: 0.004
  noise_sigma: 2.0
