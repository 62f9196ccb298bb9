#include "estimator_params.hpp"

#include <cmath>

#include "msl/robot_description/robot_description.hpp"

namespace msl::trajectory_estimator {

void declare_estimator_core_params(params::ParameterSet& s, EstimatorParams* c, EstimatorNodeParams* n) {
  s.declare("motion_model", &n->motion_model,
            "flight model: drag (quadratic drag, default) | ballistic (paper eq. 7, drag-free)")
      .choices({"ballistic", "drag"});

  auto& m = c->measurement;
  s.declare("measurement.pixel_sigma_px", &m.pixel_sigma_px, "centre sigma when a candidate has none [px]")
      .range(0.01, 20);
  s.declare("measurement.radius_sigma_px", &m.radius_sigma_px, "radius sigma when a candidate has none [px]")
      .range(0.01, 20);
  s.declare("measurement.pose_position_sigma_m", &m.pose_position_sigma_m,
            "camera position noise added to R [m]")
      .range(0, 1);
  s.declare("measurement.pose_heading_sigma_rad", &m.pose_heading_sigma_rad,
            "camera heading noise in R [rad]")
      .range(0, 1);
  s.declare("measurement.min_radius_px", &m.min_radius_px, "smallest accepted apparent radius [px]")
      .range(0, 100);
  s.declare("measurement.max_radius_px", &m.max_radius_px, "largest accepted apparent radius [px]")
      .range(1, 1000);
  s.declare("measurement.border_sigma_px", &m.border_sigma_px,
            "sigma floor of a ball cut by the image border [px]")
      .range(0, 1000);
  s.declare("measurement.radius_sigma_fraction", &m.radius_sigma_fraction,
            "radius sigma floor as a fraction of the radius (edge-model bias)")
      .range(0, 1);
  s.declare("measurement.stamp_sigma_s", &m.stamp_sigma_s, "1-sigma of an image stamp vs the exposure [s]")
      .range(0, 0.1);
  s.declare(
       "measurement.pose_timing_sigma_s", &m.pose_timing_sigma_s,
       "1-sigma of the camera heading's timing in the pose history, times the yaw rate on the azimuth [s]")
      .range(0, 0.1);
  s.declare("measurement.distance_model", &n->distance_model,
            "range from radius: exact_sphere (R / sin alpha) | paper_small_angle (eq. 6)")
      .choices({"exact_sphere", "paper_small_angle"});

  auto& p = c->physics;
  s.declare("physics.gravity_mps2", &p.gravity_mps2, "gravity [m/s^2]").range(9.0, 10.5);
  s.declare("physics.ball_radius_m", &p.ball_radius_m, "ball radius [m]").range(0.05, 0.2);
  s.declare("physics.ball_mass_kg", &p.ball_mass_kg, "ball mass [kg]").range(0.1, 1.0);
  s.declare("physics.drag_coefficient", &p.drag_coefficient, "Cd prior mean, or Cd when not estimated")
      .range(0, 1.5);
  s.declare("physics.estimate_drag_coefficient", &p.estimate_drag_coefficient,
            "drag model: estimate Cd per flight (7th unknown of the ML fit and the EKF)");
  s.declare("physics.drag_coefficient_sigma", &p.drag_coefficient_sigma, "1-sigma of the Cd prior")
      .range(1e-4, 10);
  s.declare("physics.drag_coefficient_min", &p.drag_coefficient_min, "lower bound of the fitted Cd")
      .range(0, 1.5);
  s.declare("physics.drag_coefficient_max", &p.drag_coefficient_max, "upper bound of the fitted Cd")
      .range(0, 5);
  s.declare("physics.learn_drag_coefficient", &p.learn_drag_coefficient,
            "learn the ball's Cd from finished flights: each narrows the prior of the next");
  s.declare("physics.drag_coefficient_flight_sigma", &p.drag_coefficient_flight_sigma,
            "spread of one ball's Cd from flight to flight (the learned prior's floor)")
      .range(1e-4, 1);
  s.declare("physics.drag_learning_max_sigma", &p.drag_learning_max_sigma,
            "a flight whose data alone tell Cd worse than this is not learned from")
      .range(1e-4, 10);
  s.declare("physics.air_density_kgpm3", &p.air_density_kgpm3, "air density [kg/m^3]").range(0.5, 1.5);
  s.declare("physics.restitution", &p.restitution, "vertical restitution at a bounce").range(0, 1);
  s.declare("physics.bounce_tangential_retention", &p.bounce_tangential_retention,
            "horizontal velocity kept at a bounce")
      .range(0, 1);
  s.declare("physics.rolling_deceleration_mps2", &p.rolling_deceleration_mps2, "rolling deceleration [m/s^2]")
      .range(0, 10);
  s.declare("physics.rolling_max_vz_mps", &p.rolling_max_vz_mps,
            "below this bounce speed the ball rolls [m/s]")
      .range(0, 10);
  s.declare("physics.rk4_max_step_s", &p.rk4_max_step_s, "RK4 step of the drag model [s]").range(1e-4, 0.1);

  auto& ml = c->ml;
  s.declare("ml.min_measurements", &ml.min_measurements, "fewest measurements of a usable ML fit")
      .range(4, 100);
  s.declare("ml.max_measurements", &ml.max_measurements, "most measurements in one fit").range(6, 1000);
  s.declare("ml.max_iterations", &ml.max_iterations, "Levenberg-Marquardt iterations").range(1, 500);
  s.declare("ml.cost_probability", &ml.cost_probability, "chi-square(3N-6) quantile the cost must stay under")
      .range(0.5, 0.999999);
  s.declare("ml.max_position_sigma_m", &ml.max_position_sigma_m, "max position sigma of a usable fit [m]")
      .range(0.001, 100);
  s.declare("ml.max_velocity_sigma_mps", &ml.max_velocity_sigma_mps,
            "max velocity sigma of a usable fit [m/s]")
      .range(0.001, 100);
  s.declare("ml.ekf_handoff_measurements", &ml.ekf_handoff_measurements,
            "measurements before the EKF takes over")
      .range(4, 1000);

  auto& e = c->ekf;
  s.declare("ekf.variant", &n->ekf_variant, "state: initial_state (paper 3.5) | current_state")
      .choices({"initial_state", "current_state"});
  s.declare("ekf.q_position_m2ps", &e.q_position_m2ps, "initial-state Q, position [m^2/s]").range(0, 10);
  s.declare("ekf.q_velocity_m2ps3", &e.q_velocity_m2ps3, "initial-state Q, velocity [m^2/s^3]").range(0, 10);
  s.declare("ekf.q_acceleration_m2ps3", &e.q_acceleration_m2ps3, "current-state acceleration PSD [m^2/s^3]")
      .range(0, 100);
  s.declare("ekf.q_drag_coefficient_1ps", &e.q_drag_coefficient_1ps, "random walk of an estimated Cd [1/s]")
      .range(0, 10);
  s.declare("ekf.gate_probability", &e.gate_probability, "chi-square(3) innovation gate")
      .range(0.5, 0.999999);

  auto& t = c->tracker;
  s.declare("tracker.max_candidates_per_frame", &t.max_candidates_per_frame, "candidates kept per frame")
      .range(1, 10000);
  s.declare("tracker.max_tracks", &t.max_tracks,
            "most live (not rejected) tracks; the stalest unfitted one makes room")
      .range(1, 1000);
  s.declare("tracker.association_gate_probability", &t.association_gate_probability, "chi-square(3) gate")
      .range(0.5, 0.999999);
  s.declare("tracker.tentative_max_speed_mps", &t.tentative_max_speed_mps,
            "max ball speed, first association [m/s]")
      .range(1, 100);
  s.declare("tracker.tentative_gate_sigma_rad", &t.tentative_gate_sigma_rad, "tentative angular slack [rad]")
      .range(0, 1);
  s.declare("tracker.tentative_max_log_range_ratio", &t.tentative_max_log_range_ratio,
            "max |log(d_candidate / d_predicted)| of tentative tracks")
      .range(0, 5);
  s.declare("tracker.static_gate_pose_sigma_rad", &t.static_gate_pose_sigma_rad,
            "bearing slack of a static track's gate [rad]")
      .range(0, 1);
  s.declare("tracker.static_probability", &t.static_probability,
            "chi-square(3N-3) quantile of the static test")
      .range(0.5, 0.999999);
  s.declare("tracker.clutter_timeout_s", &t.clutter_timeout_s,
            "rejected track forgotten after no update for [s]")
      .range(0, 60);
  s.declare("tracker.max_clutter", &t.max_clutter, "rejected tracks remembered").range(0, 100000);
  s.declare("tracker.tentative_timeout_s", &t.tentative_timeout_s, "tentative track removed after [s]")
      .range(0.01, 10);
  s.declare("tracker.max_age_s", &t.max_age_s, "fitted track lost after no update for [s] (coasts before)")
      .range(0.01, 10);
  s.declare("tracker.lost_keep_s", &t.lost_keep_s, "lost track pruned after [s]").range(0, 60);
  s.declare("tracker.max_ml_failures", &t.max_ml_failures, "inconsistent ML fits before 'not ballistic'")
      .range(1, 1000);
  s.declare("tracker.min_speed_mps", &t.min_speed_mps, "slower fitted tracks are static [m/s]").range(0, 50);
  s.declare("tracker.field_length_m", &t.field_length_m, "field length along x [m]").range(1, 100);
  s.declare("tracker.field_width_m", &t.field_width_m, "field width along y [m]").range(1, 100);
  s.declare("tracker.field_margin_m", &t.field_margin_m, "margin beyond the field [m]").range(0, 20);
  s.declare("tracker.max_height_m", &t.max_height_m, "trajectories above are rejected [m]").range(0.5, 100);
  s.declare("tracker.camera_locked_max_px", &t.camera_locked_max_px,
            "image spread of a camera-locked object [px]")
      .range(0, 100);
  s.declare("tracker.camera_locked_min_motion_m", &t.camera_locked_min_motion_m,
            "camera motion to judge it [m]")
      .range(0, 10);
  s.declare("tracker.camera_locked_min_turn_rad", &t.camera_locked_min_turn_rad, "or camera turn [rad]")
      .range(0, 10);
  s.declare("tracker.segment_nis_probability", &t.segment_nis_probability, "large-NIS quantile")
      .range(0.5, 0.9999999);
  s.declare("tracker.segment_nis_count", &t.segment_nis_count, "large NIS in a row for a new segment")
      .range(1, 100);
  s.declare("tracker.bounce_position_sigma_m", &t.bounce_position_sigma_m, "position noise at a bounce [m]")
      .range(0, 10);
  s.declare("tracker.bounce_velocity_sigma_mps", &t.bounce_velocity_sigma_mps,
            "velocity noise at a bounce [m/s]")
      .range(0, 10);
  s.declare("tracker.goal_x_m", &t.goal_x_m, "goal line plane x [m]").range(-100, 100);
  s.declare("tracker.goal_half_width_m", &t.goal_half_width_m, "goal mouth half width [m]").range(0, 10);
  s.declare("tracker.goal_height_m", &t.goal_height_m, "goal mouth height [m]").range(0, 10);
  s.declare("tracker.max_prediction_horizon_s", &t.max_prediction_horizon_s, "prediction horizon [s]")
      .range(0.1, 60);
}

void declare_estimator_params(params::ParameterSet& s, EstimatorParams* c, EstimatorNodeParams* n) {
  declare_estimator_core_params(s, c, n);
  s.declare("pose_source", &n->pose_source, "camera pose from tf (world->base_link->kicker->camera) or odom")
      .choices({"tf", "odom"});
  s.declare("world_frame", &n->world_frame, "world frame id of /tf and of the outputs");
  s.declare("camera_frame", &n->camera_frame, "camera optical frame id in /tf");
  s.declare("max_pose_wait_s", &n->max_pose_wait_s, "a frame waits this long for its pose [s]").range(0, 1);
  s.declare("pose_lead_s", &n->pose_lead_s,
            "a frame is processed once the newest pose is within this of its stamp (the rest extrapolated, "
            "<= pose_max_extrapolation_s); 0 = wait for a pose at or after the stamp [s]")
      .range(0, 1);
  s.declare("pose_max_gap_s", &n->pose_max_gap_s, "max gap between poses bracketing an image [s]")
      .range(0.001, 10);
  s.declare("pose_max_extrapolation_s", &n->pose_max_extrapolation_s, "max pose extrapolation [s]")
      .range(0, 1);
  s.declare("robot", &n->robot,
            "robot description (config/robots/*.yaml) or dataset folder: camera mount, kicker joint, camera "
            "model before camera_info and ball from it ('' = the keys here)");
  s.declare("kicker_joint", &n->kicker_joint,
            "pose_source odom: the kicker joint's name in /robot/joint_states");
  s.declare("camera_in_kicker", &n->camera_in_kicker,
            "pose_source odom: camera in kicker x y z [m] roll pitch yaw [rad] (optical frame)")
      .size(6);
  s.declare("fallback_intrinsics", &n->fallback_intrinsics,
            "fx fy cx cy [px] until camera_info arrives; [] = wait");
  s.declare("fallback_distortion", &n->fallback_distortion, "k1 k2 p1 p2 k3 with fallback_intrinsics")
      .size(5);
  s.declare("marker_points", &n->marker_points, "points per predicted-trajectory line strip").range(2, 1000);
  s.declare("observations.publish", &n->publish_observations,
            "publish /ball/observations (candidates with the camera's world pose, for the team estimator)");
  s.declare("observations.localisation_position_sigma_m", &n->localisation_position_sigma_m,
            "self-localisation sigma of the camera position, per axis [m]")
      .range(0, 10);
  s.declare("observations.localisation_heading_sigma_rad", &n->localisation_heading_sigma_rad,
            "self-localisation sigma of the camera heading [rad]")
      .range(0, 1);
}

void finish_estimator_params(EstimatorNodeParams* node, EstimatorParams* c) {
  EstimatorNodeParams& n = *node;
  if (!n.robot.empty()) {
    const robot_description::RobotDescription r = robot_description::load_robot_description(n.robot);
    n.T_kicker_camera = r.camera.T_kicker_camera;
    n.kicker_joint = r.joints.kicker;
    n.fallback_intrinsics.assign(r.camera.intrinsics.begin(), r.camera.intrinsics.end());
    n.fallback_distortion.assign(r.camera.distortion.begin(), r.camera.distortion.end());
    c->physics.ball_radius_m = r.ball.radius_m;
    c->physics.ball_mass_kg = r.ball.mass_kg;
  }
  c->motion_model = n.motion_model == "ballistic" ? MotionModelType::kBallistic : MotionModelType::kDrag;
  c->measurement.distance_model =
      n.distance_model == "paper_small_angle" ? DistanceModel::kPaperSmallAngle : DistanceModel::kExactSphere;
  c->ekf.variant = n.ekf_variant == "current_state" ? EkfVariant::kCurrentState : EkfVariant::kInitialState;
}

ObservationPoseSigmas observation_pose_sigmas(const EstimatorNodeParams& node, const MeasurementParams& m) {
  return {std::hypot(node.localisation_position_sigma_m, m.pose_position_sigma_m),
          std::hypot(node.localisation_heading_sigma_rad, m.pose_heading_sigma_rad)};
}

}  // namespace msl::trajectory_estimator
