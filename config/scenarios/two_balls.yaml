# Two balls in flight at once: an opponent lobs from 6.7 m and, 0.3 s later, a second ball comes from the
# left (a rebound, a second ball on a training field). Both get their own track; neither is a false track.
name: two_balls
robot_description: ../robots/goalkeeper.yaml   # wheels, IMU, camera and mount, ball
seed: 81
duration_s: 2.6
ball: {color_bgr: [0, 110, 255], initial_position_m: [-3.5, 0.6, 0.11]}
physics: {gravity_mps2: 9.81, drag_coefficient: 0.25, restitution: 0.65, rolling_friction: 0.06}
kicks:
  - {time_s: 0.3, position_m: [-3.5, 0.6, 0.11], speed_mps: 9.2, elevation_deg: 38.0, azimuth_deg: 177.0}
other_balls:
  - initial_position_m: [-4.0, -1.5, 0.11]
    color_bgr: [10, 120, 255]
    kicks:
      - {time_s: 0.6, position_m: [-4.0, -1.5, 0.11], speed_mps: 8.6, elevation_deg: 42.0, azimuth_deg: 172.0}
robot:
  initial_pose: {x_m: -10.2, y_m: 0.0, theta_deg: 0.0}
camera:
  exposure_s: 0.004
  noise_sigma: 2.0
