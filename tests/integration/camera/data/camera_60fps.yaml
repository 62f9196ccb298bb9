# camera_pacing.sh: a 60 fps camera (the default robot otherwise), a still robot, no kick.
name: camera_60fps
seed: 6
duration_s: 2.0
camera: {rate_hz: 60, exposure_s: 0.004}
robot: {initial_pose: {x_m: -9.0, y_m: 0.0, theta_deg: 0.0}}
