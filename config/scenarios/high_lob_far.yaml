# High lob with strong drag landing and bouncing far away in view: Cd 0.35, 12 m/s at 45 deg, apex 3.4 m,
# landing 15 m from the robot (the ball is 4-8 px wide over most of the flight), stamps jittered +-1 ms.
name: high_lob_far
robot_description: ../robots/low_camera.yaml   # wheels, IMU, camera and mount, ball
seed: 41
duration_s: 3.2
ball: {color_bgr: [0, 110, 255], initial_position_m: [-6.0, 0.5, 0.11]}
physics: {gravity_mps2: 9.81, drag_coefficient: 0.35, restitution: 0.65, rolling_friction: 0.06}
kicks:
  - {time_s: 0.5, position_m: [-6.0, 0.5, 0.11], speed_mps: 12.0, elevation_deg: 45.0, azimuth_deg: 5.7}
robot:
  initial_pose: {x_m: -9.0, y_m: -0.5, theta_deg: 0.0}
camera:
  exposure_s: 0.005
  noise_sigma: 3.0
  stamp_jitter_s: 0.001
