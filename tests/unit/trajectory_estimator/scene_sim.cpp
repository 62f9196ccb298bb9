#include "scene_sim.hpp"

#include "msl/geometry/sphere_outline.hpp"

#include <cmath>

#include <Eigen/LU>

namespace msl::trajectory_estimator::sim {

geometry::PinholeCamera default_camera() {
  geometry::CameraIntrinsics k;  // defaults: f = 554, 640x480, centre (320, 240)
  geometry::RadTanDistortion d;
  d.k1 = -0.08;
  d.k2 = 0.02;
  d.p1 = 0.0005;
  d.p2 = -0.0003;
  return geometry::PinholeCamera(k, d);
}

geometry::Pose3 default_mount() {
  return geometry::Pose3(geometry::optical_rotation(0.0, 10.0 * M_PI / 180.0),
                         Eigen::Vector3d(0.15, 0.0, 0.6));
}

geometry::PlanarPose RobotMotion::robot_at(double t) const {
  geometry::PlanarPose p = start;
  p.x_m += speed_mps * t * std::cos(start.theta_rad);
  p.y_m += speed_mps * t * std::sin(start.theta_rad);
  return p;
}

geometry::Pose3 RobotMotion::camera_pose(double t) const {
  return geometry::camera_pose_in_world(robot_at(t), kicker_at(t), mount);
}

RobotMotion static_robot() { return RobotMotion{}; }

RobotMotion moving_robot() {
  RobotMotion r;
  r.start = geometry::PlanarPose{-10.5, -1.6, M_PI / 2};  // drives along +y at 1 m/s
  r.speed_mps = 1.0;
  r.kicker_angle0_rad = -M_PI / 2 - 0.15;  // camera yaw -0.15 rad, turning left
  r.kicker_rate_radps = 0.5;
  return r;
}

Vector6d Kick::at(double t) const {
  PhysicsParams p = physics;
  p.rk4_max_step_s = 0.002;
  return MotionModel(model, p).propagate(x0, t - t0_s);
}

double Kick::impact_time() const {
  PhysicsParams p = physics;
  p.rk4_max_step_s = 0.002;
  return t0_s + *MotionModel(model, p).time_to_floor(x0, 10.0);
}

Eigen::Vector2d Kick::impact_point() const { return at(impact_time()).head<2>(); }

Kick make_lob(double speed, double elevation_deg, const Eigen::Vector2d& landing, double t0) {
  const double g = 9.81;
  const double el = elevation_deg * M_PI / 180.0;
  const double vz = speed * std::sin(el), vh = speed * std::cos(el);
  const double range = vh * 2.0 * vz / g;
  const double heading = M_PI + 0.08;  // towards our goal, slightly to the side
  Kick k;
  k.t0_s = t0;
  k.x0 << landing.x() - range * std::cos(heading), landing.y() - range * std::sin(heading), kBallRadius,
      vh * std::cos(heading), vh * std::sin(heading), vz;
  return k;
}

Kick random_lob(std::mt19937& rng) {
  std::uniform_real_distribution<double> speed(8.6, 9.5), el(17.0, 46.0), lx(-7.5, -6.0), ly(-0.5, 1.0);
  // One draw per statement (a call's argument order is the compiler's): gcc's order, last first.
  const double y = ly(rng), x = lx(rng), elevation = el(rng), v = speed(rng);
  return make_lob(v, elevation, Eigen::Vector2d(x, y));
}

std::optional<BallCandidate> render(const Eigen::Vector3d& ball_world, const geometry::Pose3& T_wc,
                                    const geometry::PinholeCamera& camera, std::mt19937* rng,
                                    double sigma_px) {
  const Eigen::Vector3d pc = T_wc.inverse().transform(ball_world);
  const double d = pc.norm();
  if (pc.z() < 0.3 || d <= kBallRadius * 1.5) return std::nullopt;
  // What the detector reports: the least-squares circle through the silhouette (the cone's outline).
  const auto circle = geometry::cone_outline_circle(camera, pc / d, std::asin(kBallRadius / d));
  if (!circle) return std::nullopt;
  const Eigen::Vector2d centre(circle->u, circle->v);
  const double r = circle->radius;
  BallCandidate c;
  c.u_px = centre.x();
  c.v_px = centre.y();
  c.radius_px = r;
  c.sigma_center_px = sigma_px;
  c.sigma_radius_px = sigma_px;
  if (!camera.in_image(centre, r) || r < 2.0) return std::nullopt;
  if (rng != nullptr && sigma_px > 0.0) {
    std::normal_distribution<double> n(0.0, sigma_px);
    c.u_px += n(*rng);
    c.v_px += n(*rng);
    c.radius_px += n(*rng);
  }
  return c;
}

Observation observe(const Kick& kick, const RobotMotion& robot, const geometry::PinholeCamera& camera,
                    const MeasurementParams& mparams, const ObserveOptions& opt, std::mt19937* rng) {
  Observation obs;
  const double t_end = kick.impact_time();
  std::normal_distribution<double> n01(0.0, 1.0);
  geometry::PoseHistory history(geometry::PoseHistoryParams{4096, 0.05, 0.01});
  if (opt.use_pose_history) {
    for (double t = kick.t0_s - 0.1; t < t_end + 0.1; t += 0.005) {
      geometry::Pose3 p = robot.camera_pose(t);
      p.translation += opt.pose_position_sigma_m * Eigen::Vector3d(n01(*rng), n01(*rng), 0.0);
      p.rotation = (geometry::yaw_rotation(opt.pose_heading_sigma_rad * n01(*rng)) * p.rotation).normalized();
      history.insert(stamp_of(t), p);
    }
  }
  bool seen = false;
  for (int k = 0;; ++k) {
    const TimeNs stamp = stamp_of(kick.t0_s + opt.first_frame_delay_s) + k * kFramePeriodNs;
    const double t = to_seconds(stamp) - 1.0;
    if (t >= t_end || static_cast<int>(obs.measurements.size()) >= opt.max_measurements) break;
    const Vector6d x = kick.at(t);
    // The image shows the ball (and the camera) at the exposure, off the stamp by the jitter.
    const double t_exposure =
        t + (opt.stamp_jitter_s > 0.0 && rng != nullptr
                 ? std::uniform_real_distribution<double>(-1.0, 1.0)(*rng) * opt.stamp_jitter_s
                 : 0.0);
    const geometry::Pose3 pose = robot.camera_pose(t_exposure);
    const Vector6d x_exposure = kick.at(t_exposure);
    const auto clean = render(x.head<3>(), robot.camera_pose(t), camera, nullptr, 0.0);
    const auto cand = render(x_exposure.head<3>(), pose, camera, rng, opt.pixel_sigma_px);
    if (!clean || !cand) {
      if (seen) break;
      continue;
    }
    geometry::Pose3 est_pose = robot.camera_pose(t);  // looked up at the stamp
    if (opt.use_pose_history) {
      const auto p = history.lookup(stamp);
      if (!p) continue;
      est_pose = *p;
    } else if (opt.pose_position_sigma_m > 0.0 || opt.pose_heading_sigma_rad > 0.0) {
      est_pose.translation += opt.pose_position_sigma_m * Eigen::Vector3d(n01(*rng), n01(*rng), 0.0);
      est_pose.rotation =
          (geometry::yaw_rotation(opt.pose_heading_sigma_rad * n01(*rng)) * est_pose.rotation).normalized();
    }
    const MeasurementResult m = make_measurement(*cand, stamp, camera, est_pose, mparams, kBallRadius);
    if (!m.measurement) continue;
    seen = true;
    obs.measurements.push_back(*m.measurement);
    obs.truth.push_back(x);
    obs.true_poses.push_back(robot.camera_pose(t));
    obs.clean_candidates.push_back(*clean);
  }
  return obs;
}

Matrix6d crlb(const Observation& obs, const geometry::PinholeCamera& camera,
              const MeasurementParams& mparams) {
  Matrix6d info = Matrix6d::Zero();
  const TimeNs t_ref = obs.measurements.front().stamp;
  for (std::size_t k = 0; k < obs.measurements.size(); ++k) {
    const auto m = make_measurement(obs.clean_candidates[k], obs.measurements[k].stamp, camera,
                                    obs.true_poses[k], mparams, kBallRadius);
    const double t = to_seconds(obs.measurements[k].stamp - t_ref);
    Eigen::Matrix<double, 3, 6> a;
    a << Eigen::Matrix3d::Identity(), t * Eigen::Matrix3d::Identity();
    const Eigen::Matrix<double, 3, 6> h =
        measurement_jacobian(obs.truth[k].head<3>(), obs.true_poses[k].translation) * a;
    info += h.transpose() * m.measurement->covariance.inverse() * h;
  }
  return info.inverse();
}

}  // namespace msl::trajectory_estimator::sim
