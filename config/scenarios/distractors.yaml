# Lob with orange objects in the audience and a second ball off the field, seen by a robot looking towards the
# side of the field.
name: distractors
robot_description: ../robots/default.yaml   # wheels, IMU, camera and mount, ball
seed: 33
duration_s: 2.5
ball: {initial_position_m: [-3.0, 3.0, 0.11]}
kicks:
  - {time_s: 0.3, position_m: [-3.0, 3.0, 0.11], speed_mps: 8.8, elevation_deg: 40.0, azimuth_deg: 195.0}
robot:
  initial_pose: {x_m: -9.5, y_m: 1.0, theta_deg: 25.0}
distractors:
  - {name: second_ball, shape: sphere, radius_m: 0.11, position_m: [-2.0, 7.6, 0.11], color_bgr: [0, 110, 255]}
  - {name: balloon, shape: sphere, radius_m: 0.18, position_m: [1.0, 9.7, 2.0], color_bgr: [10, 100, 250],
     amplitude_m: [1.0, 0.0, 0.3], frequency_hz: 0.5}
  - {name: fan_ball, shape: sphere, radius_m: 0.12, position_m: [-4.5, 9.8, 1.4], color_bgr: [0, 120, 255],
     amplitude_m: [0.0, 0.0, 0.4], frequency_hz: 1.2}
  - {name: orange_shirt, shape: box, size_m: [0.5, 0.2, 0.6], position_m: [-1.0, 9.85, 1.3],
     color_bgr: [20, 100, 240]}
