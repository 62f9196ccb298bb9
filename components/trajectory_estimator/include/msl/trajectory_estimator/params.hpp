// All parameters of the trajectory estimator core, with in-code defaults. config/trajectory_estimator.yaml
// carries the same keys (nested the same way) with the same values; the node's loader fills this struct.
#pragma once

#include <cstddef>

namespace msl::trajectory_estimator {

/// How bearing and distance come from the candidate's circle.
enum class DistanceModel {
  kExactSphere,      ///< the cone of the silhouette circle: its axis, R / sin(half-angle) (default)
  kPaperSmallAngle,  ///< paper eq. 5-6: the ray through the centre, R / (angh(edge right) - angh(centre))
};

/// Motion model of a flight segment.
enum class MotionModelType {
  kBallistic,  ///< paper eq. 7, gravity only
  kDrag,       ///< gravity + quadratic air drag, RK4 (default)
  kRolling,    ///< on the floor, constant deceleration opposite to the velocity, no gravity
};

/// EKF state choice.
enum class EkfVariant {
  kInitialState,  ///< paper section 3.5: state = position/velocity at the segment reference time (default)
  kCurrentState,  ///< state = position/velocity now, propagated by the motion model, acceleration process
                  ///< noise
};

/// Measurement model (paper eq. 5, 6, 9, 12) parameters. YAML section `measurement`.
struct MeasurementParams {
  double pixel_sigma_px = 0.5;   ///< centre sigma used when a candidate gives none (or an invalid one) [px]
  double radius_sigma_px = 0.5;  ///< radius sigma used when a candidate gives none [px]
  double pose_position_sigma_m = 0.0;   ///< camera position noise added to R (per axis) [m]
  double pose_heading_sigma_rad = 0.0;  ///< camera heading noise added to R (azimuth) [rad]
  /// 1-sigma of an image stamp against the true exposure mid-point (drivers stamp on arrival or with jitter;
  /// +-1 ms uniform is 0.58 ms). A ball moving across the view, or a camera turning, moves that much further:
  /// added to R as (dh/dp v)^2 sigma^2 for the ball and (yaw rate sigma)^2 on the azimuth [s]
  double stamp_sigma_s = 0.0006;
  /// 1-sigma of the camera heading's timing in the pose history: a pose source that fuses 100-200 Hz wheel
  /// rates at the end of their interval lags by half a sample period while the yaw rate changes (our nav
  /// fuser fuses them at the middle; a robot's own odometry may not), and sensor drivers stamp late. Added
  /// on the azimuth as (yaw rate sigma)^2 with the stamp term [s]
  double pose_timing_sigma_s = 0.0025;
  double min_radius_px = 1.0;    ///< candidates with a smaller apparent radius are rejected [px]
  double max_radius_px = 200.0;  ///< candidates with a larger apparent radius are rejected [px]
  double border_sigma_px = 1.5;  ///< centre and radius sigma floor of a ball cut by the image border [px]
  double radius_sigma_fraction =
      0.01;  ///< radius sigma floor as a fraction of the radius (edge-model bias) [-]
  DistanceModel distance_model =
      DistanceModel::kExactSphere;  ///< YAML `distance_model`: exact_sphere | paper_small_angle
};

/// Ball and environment physics. YAML section `physics`.
struct PhysicsParams {
  double gravity_mps2 = 9.81;   ///< gravity magnitude [m/s^2]
  double ball_radius_m = 0.11;  ///< FIFA size 5 ball radius [m]
  double ball_mass_kg = 0.43;   ///< ball mass [kg]
  double drag_coefficient =
      0.3;  ///< Cd prior mean (the value used when it is not estimated), drag model only
  bool estimate_drag_coefficient = true;  ///< drag model: Cd is a 7th unknown of the ML fit and the EKF
  double drag_coefficient_sigma = 0.1;    ///< 1-sigma of the Cd prior (footballs: 0.15-0.5) [-]
  double drag_coefficient_min = 0.0;      ///< bounds of the fitted Cd [-]
  double drag_coefficient_max = 1.2;
  /// Learn the match ball's Cd from the flights tracked: each finished flight narrows the prior of the next
  /// (drag_learning.hpp); two flights in a row far off start over (another ball). Off for one robot: one
  /// camera's Cd of a flight absorbs what its range from the radius gets wrong (0.22 for a true 0.25 on the
  /// keeper's lobs), and a prior narrowed to that misleads every later flight. On for a team
  /// (team_estimator_params), whose bearings measure range and whose Cd is unbiased.
  bool learn_drag_coefficient = false;
  double drag_coefficient_flight_sigma = 0.02;  ///< one ball's Cd from flight to flight (spin, speed) [-]
  double drag_learning_max_sigma = 0.05;  ///< a flight whose data tell Cd worse than this teaches nothing [-]
  double air_density_kgpm3 = 1.2;         ///< air density [kg/m^3]
  double restitution = 0.65;              ///< vertical coefficient of restitution at a floor bounce
  double bounce_tangential_retention = 0.8;  ///< fraction of horizontal velocity kept at a bounce
  double rolling_deceleration_mps2 = 0.6;    ///< rolling-model deceleration [m/s^2]
  double rolling_max_vz_mps = 1.0;  ///< after a bounce below this vertical speed the ball rolls [m/s]
  double rk4_max_step_s =
      0.05;  ///< RK4 step of the drag model: 6e-8 m off a 1 mm step after 1.5 s of a 12 m/s lob [s]
};

/// Maximum Likelihood batch fit (paper section 3.4). YAML section `ml`.
struct MlParams {
  int min_measurements = 4;   ///< fewest measurements for a fit (paper: 8). From 4 on the fit is efficient
                              ///< and consistent (test MlCrlb.SmallestSafeMeasurementCount) and leaves 6
                              ///< dof for the chi-square test; the sigma limits below decide when a fit is
                              ///< usable in poor geometry. 4 confirms a lob within 6 frames of the kick even
                              ///< when the detector misses one frame
  int max_measurements = 40;  ///< most measurements used in one fit (oldest of the segment kept)
  int max_iterations = 20;    ///< Ceres Levenberg-Marquardt iterations
  double cost_probability = 0.999;      ///< chi-square(3N-6) quantile the cost must stay under
  double max_position_sigma_m = 0.5;    ///< sqrt(trace) of the position covariance at t_ref must be below [m]
  double max_velocity_sigma_mps = 3.0;  ///< sqrt(trace) of the velocity covariance must be below [m/s]
  int ekf_handoff_measurements = 10;    ///< the EKF takes over once the fit is usable and has this many
};

/// Extended Kalman filter (paper section 3.5). YAML section `ekf`.
struct EkfParams {
  EkfVariant variant = EkfVariant::kInitialState;  ///< YAML `variant`: initial_state | current_state
  double q_position_m2ps = 2e-8;         ///< initial-state variant: P += Q dt, position diagonal [m^2/s]
  double q_velocity_m2ps3 = 2e-7;        ///< initial-state variant: P += Q dt, velocity diagonal [m^2/s^3]
  double q_acceleration_m2ps3 = 1e-3;    ///< current-state variant: white acceleration noise PSD [m^2/s^3]
  double q_drag_coefficient_1ps = 1e-5;  ///< random walk of an estimated Cd: P_cd += q dt [1/s]
  double gate_probability = 0.999;       ///< chi-square(3) innovation gate probability
};

/// Multi-target manager. YAML section `tracker`.
struct TrackerParams {
  std::size_t max_candidates_per_frame = 32;  ///< extra candidates (lowest score first) are dropped [count]
  std::size_t max_tracks = 24;  ///< live (not rejected) tracks; beyond, the stalest unfitted one makes room
  double association_gate_probability = 0.999;  ///< chi-square(3) gate on predicted z for ml/ekf tracks
  double tentative_max_speed_mps = 15.0;        ///< max ball speed assumed for the first association [m/s]
  double tentative_gate_sigma_rad = 0.02;       ///< angular gate slack of tentative tracks [rad]
  double tentative_max_log_range_ratio = 0.5;   ///< max |log(d_candidate / d_predicted)| for tentative tracks
  double static_gate_pose_sigma_rad = 0.003;    ///< bearing slack of a static track's gate (pose drift) [rad]
  double static_probability = 0.999;            ///< chi-square(3N-3) quantile of the static-object test
  double tentative_timeout_s = 0.15;  ///< a tentative track (no fit) with no update this long is removed [s]
  double max_age_s = 0.4;  ///< a track with a flight fit and no update this long becomes lost (coasts before;
                           ///< 0.4 s = 11 missed frames at 30 fps, a robot passing in front) [s]
  double clutter_timeout_s = 1.5;  ///< a rejected track (clutter) with no update this long is forgotten [s]
  std::size_t max_clutter = 256;   ///< rejected tracks remembered; the least recently seen go first
  double lost_keep_s = 0.5;        ///< a lost track is pruned after this [s]
  int max_ml_failures = 8;         ///< inconsistent ML fits (after min) before rejecting "not ballistic"
  double min_speed_mps = 1.5;      ///< slower fitted tracks are rejected as static [m/s]
  double field_length_m = 22.0;    ///< field length along world x [m]
  double field_width_m = 14.0;     ///< field width along world y [m]
  double field_margin_m = 1.0;     ///< trajectories beyond field + margin are rejected [m]
  double max_height_m = 8.0;       ///< trajectories above this are rejected [m]
  double camera_locked_max_px = 3.0;         ///< image-space spread below this while the camera moves ...
  double camera_locked_min_motion_m = 0.15;  ///< ... at least this far (or turns camera_locked_min_turn_rad)
  double camera_locked_min_turn_rad = 0.1;   ///< ... means "moves with the robot" [rad]
  double segment_nis_probability = 0.99;     ///< NIS above this chi-square(3) quantile counts as large
  int segment_nis_count = 3;                 ///< this many large NIS in a row start a new segment [count]
  double bounce_position_sigma_m = 0.05;     ///< position noise added at a predicted bounce [m]
  double bounce_velocity_sigma_mps = 0.7;    ///< velocity noise added at a predicted bounce [m/s]
  double goal_x_m = -11.0;                   ///< goal line plane for the crossing prediction (our goal) [m]
  double goal_half_width_m = 1.0;            ///< goal mouth half width (for in_goal) [m]
  double goal_height_m = 1.0;                ///< goal mouth height (for in_goal) [m]
  double max_prediction_horizon_s = 3.0;     ///< predictions further ahead are not reported [s]
};

/// Everything the trajectory estimator core needs.
struct EstimatorParams {
  MeasurementParams measurement;
  PhysicsParams physics;
  /// YAML `motion_model`: drag (default; real balls have drag) | ballistic (paper eq. 7, drag-free)
  MotionModelType motion_model = MotionModelType::kDrag;
  MlParams ml;
  EkfParams ekf;
  TrackerParams tracker;
};

}  // namespace msl::trajectory_estimator
