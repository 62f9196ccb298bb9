# Trajectory estimator parameters (core struct msl::trajectory_estimator::EstimatorParams,
# components/trajectory_estimator/include/msl/trajectory_estimator/params.hpp). Every value equals the in-code
# default; keys and nesting mirror the struct fields. Frames: world (field centre, x to the opponent goal, z up).

measurement:
  pixel_sigma_px: 0.5            # centre sigma used when a candidate has none / an invalid one [px]
  radius_sigma_px: 0.5           # radius sigma used when a candidate has none [px]
  pose_position_sigma_m: 0.0     # camera position noise added to R_k, per axis [m]
  pose_heading_sigma_rad: 0.0    # camera heading noise added to the azimuth variance [rad]
  min_radius_px: 1.0             # smaller apparent radii are rejected [px]
  max_radius_px: 200.0           # larger apparent radii are rejected [px]
  border_sigma_px: 1.5           # centre/radius sigma floor of a ball cut by the image border (partial arc) [px]
  radius_sigma_fraction: 0.01    # radius sigma floor as a fraction of the radius (edge-model bias) [-]
  stamp_sigma_s: 0.0006          # image stamp vs true exposure, 1-sigma (+-1 ms uniform); ball motion and camera turn [s]
  pose_timing_sigma_s: 0.0025    # camera heading timing of the pose source (half a 200 Hz sample), x yaw rate [s]
  distance_model: exact_sphere   # exact_sphere (the cone of the silhouette circle: axis, R / sin alpha) | paper_small_angle (paper eq. 5-6)

physics:
  gravity_mps2: 9.81             # [m/s^2]
  ball_radius_m: 0.11            # FIFA size 5 [m]
  ball_mass_kg: 0.43             # [kg]
  drag_coefficient: 0.3          # Cd prior mean (footballs 0.15-0.5), or Cd itself when not estimated
  estimate_drag_coefficient: true  # drag model: Cd is a 7th unknown of the ML fit and the EKF, per flight
  drag_coefficient_sigma: 0.1    # 1-sigma of the Cd prior (what a flight that does not observe Cd falls back to)
  drag_coefficient_min: 0.0      # bounds of the fitted Cd
  drag_coefficient_max: 1.2
  learn_drag_coefficient: false  # each finished flight's Cd narrows the prior of the next (one ball per match);
                                 # two flights in a row far off start over (another ball). Off for one camera,
                                 # whose per-flight Cd is biased by its range from the radius; on for a team
  drag_coefficient_flight_sigma: 0.02  # one ball's Cd from flight to flight (spin, speed): the learned prior's floor
  drag_learning_max_sigma: 0.05  # a flight whose data alone tell Cd worse than this is not learned from
  air_density_kgpm3: 1.2         # [kg/m^3]
  restitution: 0.65              # vertical coefficient of restitution at a floor bounce
  bounce_tangential_retention: 0.8  # fraction of horizontal velocity kept at a bounce
  rolling_deceleration_mps2: 0.6 # rolling model deceleration [m/s^2]
  rolling_max_vz_mps: 1.0        # below this vertical speed after a bounce the ball rolls [m/s]
  rk4_max_step_s: 0.05           # RK4 step of the drag model (k v h << 1) [s]

motion_model: drag               # drag (quadratic air drag, RK4; real balls) | ballistic (paper eq. 7, drag-free)

ml:
  min_measurements: 4            # fewest measurements for a fit (paper: 8; efficient from 4, see tests)
  max_measurements: 40           # most measurements in one batch fit
  max_iterations: 20             # Ceres Levenberg-Marquardt iterations
  cost_probability: 0.999        # chi-square(3N-6) quantile the fit cost must stay under
  max_position_sigma_m: 0.5      # sqrt(trace) of the position covariance must be below [m]
  max_velocity_sigma_mps: 3.0    # sqrt(trace) of the velocity covariance must be below [m/s]
  ekf_handoff_measurements: 10   # the EKF takes over once the fit is usable with this many measurements

ekf:
  variant: initial_state         # initial_state (paper 3.5) | current_state
  q_position_m2ps: 2.0e-8        # initial-state: P += Q dt, position diagonal [m^2/s]
  q_velocity_m2ps3: 2.0e-7       # initial-state: P += Q dt, velocity diagonal [m^2/s^3]
  q_acceleration_m2ps3: 1.0e-3   # current-state: white acceleration noise PSD [m^2/s^3]
  q_drag_coefficient_1ps: 1.0e-5 # random walk of an estimated Cd: P_cd += q dt [1/s]
  gate_probability: 0.999        # chi-square(3) innovation gate

tracker:
  max_candidates_per_frame: 32   # extra candidates (lowest score first) are dropped
  max_tracks: 24                 # live (not rejected) tracks; beyond, the stalest unfitted one makes room
  association_gate_probability: 0.999  # chi-square(3) gate on the predicted measurement (ml/ekf tracks)
  tentative_max_speed_mps: 15.0  # max ball speed assumed for a tentative track's first association [m/s]
  tentative_gate_sigma_rad: 0.02 # angular gate slack of tentative tracks [rad]
  tentative_max_log_range_ratio: 0.5  # max |log(d_candidate / d_predicted)| for tentative tracks
  static_gate_pose_sigma_rad: 0.003  # bearing slack of a static track's gate (camera pose drift) [rad]
  static_probability: 0.999      # chi-square(3N-3) quantile of the static-object test
  tentative_timeout_s: 0.15      # tentative track without a fit and without update this long is removed [s]
  max_age_s: 0.4                 # track with a flight fit without update this long becomes lost; coasts before [s]
  clutter_timeout_s: 1.5         # rejected track (clutter: audience, static objects) forgotten after [s]
  max_clutter: 256               # rejected tracks remembered (least recently seen forgotten first)
  lost_keep_s: 0.5               # a lost track is removed after this [s]
  max_ml_failures: 8             # inconsistent ML fits before rejecting as not ballistic
  min_speed_mps: 1.5             # slower fitted tracks are rejected as static [m/s]
  field_length_m: 22.0           # along world x [m]
  field_width_m: 14.0            # along world y [m]
  field_margin_m: 1.0            # trajectories beyond field + margin are rejected [m]
  max_height_m: 8.0              # trajectories above this are rejected [m]
  camera_locked_max_px: 3.0      # image-space spread below this while the camera moves ...
  camera_locked_min_motion_m: 0.15   # ... at least this far ...
  camera_locked_min_turn_rad: 0.1    # ... or turns this much means "moves with the robot"
  segment_nis_probability: 0.99  # NIS above this chi-square(3) quantile counts as large
  segment_nis_count: 3           # this many large NIS in a row start a new segment
  bounce_position_sigma_m: 0.05  # position noise added at a predicted bounce [m]
  bounce_velocity_sigma_mps: 0.7 # velocity noise added at a predicted bounce [m/s]
  goal_x_m: -11.0                # goal-line plane for the crossing prediction (our goal) [m]
  goal_half_width_m: 1.0         # goal mouth half width [m]
  goal_height_m: 1.0             # goal mouth height [m]
  max_prediction_horizon_s: 3.0  # predictions further ahead are not reported [s]

# Where camera poses and the camera model come from (node settings; `msl_trajectory_estimator --help` lists all).
pose_source: tf                  # tf (world -> base_link -> kicker -> camera) | odom (/odom, the kicker angle of
                                 # /robot/joint_states and the mount: paper eq. 1-2)
robot: ""                        # robot description or dataset folder: mount, kicker joint, camera model before
                                 # camera_info, ball radius and mass (instead of camera_in_kicker etc.)

# /ball/observations for a team estimator: each processed frame's candidates as world bearings and ranges, with
# the camera's world pose and its covariance (self-localisation plus measurement.pose_*).
observations:
  publish: true
  localisation_position_sigma_m: 0.05   # per axis [m]
  localisation_heading_sigma_rad: 0.005 # about the vertical [rad]
