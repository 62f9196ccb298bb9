// Paper eq. 5, 6, 9, 12 (slips fixed, see measurement.hpp).
#include "msl/trajectory_estimator/measurement.hpp"

#include "msl/geometry/sphere_outline.hpp"

#include <algorithm>
#include <cmath>

namespace msl::trajectory_estimator {
namespace {

bool positive_finite(double x) { return std::isfinite(x) && x > 0.0; }

// z(u, v, r) without covariance; false if a ray cannot be undistorted or the geometry is degenerate.
// exact_outline: (u, v, r) is the outline circle of the ball's cone (what the detector reports), inverted
// exactly; else its closed-form approximation, good enough for the Jacobian.
bool compute_z(double u, double v, double r, const geometry::PinholeCamera& camera,
               const Eigen::Matrix3d& r_wc, DistanceModel model, double ball_radius_m, bool exact_outline,
               Eigen::Vector3d* z) {
  double dist = 0.0;
  Eigen::Vector3d d;
  if (model == DistanceModel::kExactSphere) {
    // 16 outline points and 2 iterations: within 7e-6 rad of the cone (0.004 px), at 1.5 us more than the
    // closed form (bench_trajectory_estimator BM_MakeMeasurement).
    const geometry::ImageCircle circle{u, v, r};
    const auto cone = exact_outline ? geometry::cone_of_outline_circle(camera, circle, 16, 2)
                                    : geometry::approximate_cone_of_circle(camera, circle);
    if (!cone) return false;
    d = r_wc * cone->axis;
    dist = ball_radius_m / std::sin(cone->half_angle_rad);
  } else {
    // Paper eq. 5-6: the ray through (u, v); dist ~= R / (angh - angh_limit), angh_limit = world azimuth of
    // the right edge point.
    const auto ray = camera.pixel_to_ray(Eigen::Vector2d(u, v));
    const auto edge = camera.pixel_to_ray(Eigen::Vector2d(u + r, v));
    if (!ray || !edge) return false;
    d = r_wc * *ray;
    const Eigen::Vector3d de = r_wc * *edge;
    const double dh = wrap_angle(std::atan2(d.y(), d.x()) - std::atan2(de.y(), de.x()));
    if (!(std::abs(dh) > 1e-9)) return false;
    dist = ball_radius_m / std::abs(dh);
  }
  const double angv = std::asin(std::clamp(d.z(), -1.0, 1.0));
  const double angh = std::atan2(d.y(), d.x());
  *z = Eigen::Vector3d(dist, angv, angh);
  return z->allFinite();
}

}  // namespace

double wrap_angle(double a) {
  if (!std::isfinite(a)) return a;
  a = std::remainder(a, 2.0 * M_PI);  // in [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

MeasurementResult make_measurement(const BallCandidate& c, TimeNs stamp,
                                   const geometry::PinholeCamera& camera,
                                   const geometry::Pose3& T_world_camera, const MeasurementParams& params,
                                   double ball_radius_m, double camera_yaw_rate_radps,
                                   const PoseBias& pose_bias) {
  MeasurementResult out;
  if (!std::isfinite(c.u_px) || !std::isfinite(c.v_px) || !std::isfinite(c.radius_px)) {
    out.status = MeasurementStatus::kNonFinite;
    return out;
  }
  if (!(c.radius_px >= params.min_radius_px && c.radius_px <= params.max_radius_px)) {
    out.status = MeasurementStatus::kBadRadius;
    return out;
  }
  // A ball cut by the image border is fitted from its visible arc; its centre may lie up to a radius outside.
  if (!camera.in_image(Eigen::Vector2d(c.u_px, c.v_px), -c.radius_px)) {
    out.status = MeasurementStatus::kOutsideImage;
    return out;
  }
  if (!T_world_camera.is_valid()) {
    out.status = MeasurementStatus::kBadPose;
    return out;
  }
  double sc = c.sigma_center_px;
  double sr = c.sigma_radius_px;
  if (!positive_finite(sc) || sc > 1e3) {
    sc = params.pixel_sigma_px;
    out.sigma_defaulted = true;
  }
  if (!positive_finite(sr) || sr > 1e3) {
    sr = params.radius_sigma_px;
    out.sigma_defaulted = true;
  }
  // The edge model (blur, shading, the renderer or lens behind the image) biases the radius by a fraction of
  // itself that averaging over frames does not remove: a floor proportional to the radius keeps range from
  // the radius from being trusted beyond it.
  sr = std::max(sr, params.radius_sigma_fraction * c.radius_px);
  // Cut by the image border: the circle comes from a partial arc, less certain than its fit claims.
  if (!camera.in_image(Eigen::Vector2d(c.u_px, c.v_px), c.radius_px)) {
    sc = std::max(sc, params.border_sigma_px);
    sr = std::max(sr, params.border_sigma_px);
  }
  const Eigen::Matrix3d r_wc = T_world_camera.rotation.toRotationMatrix();
  Eigen::Vector3d z;
  if (!compute_z(c.u_px, c.v_px, c.radius_px, camera, r_wc, params.distance_model, ball_radius_m, true, &z)) {
    out.status = MeasurementStatus::kUndistortFailed;
    return out;
  }
  // G = dz/d(u, v, r), central differences (z is smooth; step small against the pixel sigmas).
  Eigen::Matrix3d g;
  const double h = 0.02;
  for (int i = 0; i < 3; ++i) {
    double in_p[3] = {c.u_px, c.v_px, c.radius_px};
    double in_m[3] = {c.u_px, c.v_px, c.radius_px};
    in_p[i] += h;
    in_m[i] -= h;
    Eigen::Vector3d zp, zm;
    if (!compute_z(in_p[0], in_p[1], in_p[2], camera, r_wc, params.distance_model, ball_radius_m, false,
                   &zp) ||
        !compute_z(in_m[0], in_m[1], in_m[2], camera, r_wc, params.distance_model, ball_radius_m, false,
                   &zm)) {
      out.status = MeasurementStatus::kUndistortFailed;
      return out;
    }
    g.col(i) = measurement_residual(zp, zm) / (2.0 * h);
  }
  const Eigen::Vector3d pixel_var(sc * sc, sc * sc, sr * sr);
  Eigen::Matrix3d cov = g * pixel_var.asDiagonal() * g.transpose();
  // Camera pose noise: position (isotropic) moves the apparent point, heading rotates the azimuth.
  const double sp2 = params.pose_position_sigma_m * params.pose_position_sigma_m;
  if (sp2 > 0.0) {
    const double d2 = z.x() * z.x();
    cov(0, 0) += sp2;
    cov(1, 1) += sp2 / d2;
    cov(2, 2) += sp2 / (d2 * std::max(1e-6, std::cos(z.y()) * std::cos(z.y())));
  }
  cov(2, 2) += params.pose_heading_sigma_rad * params.pose_heading_sigma_rad;
  if (std::isfinite(camera_yaw_rate_radps)) {
    const double turn2 = camera_yaw_rate_radps * camera_yaw_rate_radps *
                         (params.stamp_sigma_s * params.stamp_sigma_s +
                          params.pose_timing_sigma_s * params.pose_timing_sigma_s);
    cov(2, 2) += turn2;
  }
  Measurement m;
  m.camera_position = T_world_camera.translation;
  m.point = back_project(z, m.camera_position);
  if (pose_bias.active()) {
    const Eigen::Matrix3d d = pose_bias_jacobian(m.point, m.camera_position);
    m.pose_source = pose_bias.source;
    m.pose_bias_covariance = pose_bias.covariance;
    m.pose_bias_z_covariance = d * pose_bias.covariance * d.transpose();
    cov += m.pose_bias_z_covariance;
  }
  cov = 0.5 * (cov + cov.transpose());
  m.stamp = stamp;
  m.z = z;
  m.covariance = cov;
  m.pixel = Eigen::Vector2d(c.u_px, c.v_px);
  m.radius_px = c.radius_px;
  m.stamp_sigma_s = params.stamp_sigma_s;
  if (!m.point.allFinite() || !cov.allFinite()) {
    out.status = MeasurementStatus::kNonFinite;
    return out;
  }
  out.measurement = m;
  out.status = MeasurementStatus::kOk;
  return out;
}

Eigen::Matrix3d stamp_covariance(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& c,
                                 double stamp_sigma_s) {
  if (!(stamp_sigma_s > 0.0) || !v.allFinite()) return Eigen::Matrix3d::Zero();
  const Eigen::Vector3d j = measurement_jacobian(p, c) * v * stamp_sigma_s;
  const Eigen::Matrix3d out = j * j.transpose();
  return out.allFinite() ? out : Eigen::Matrix3d::Zero();
}

Eigen::Vector3d measurement_function(const Eigen::Vector3d& p_world, const Eigen::Vector3d& camera_world) {
  const Eigen::Vector3d d = p_world - camera_world;
  const double dist = d.norm();
  return Eigen::Vector3d(dist, std::asin(std::clamp(d.z() / dist, -1.0, 1.0)), std::atan2(d.y(), d.x()));
}

Eigen::Matrix3d measurement_jacobian(const Eigen::Vector3d& p_world, const Eigen::Vector3d& camera_world) {
  const Eigen::Vector3d d = p_world - camera_world;
  const double rho2 = d.x() * d.x() + d.y() * d.y();
  const double rho = std::sqrt(rho2);
  const double dist2 = rho2 + d.z() * d.z();
  const double dist = std::sqrt(dist2);
  Eigen::Matrix3d j;
  j.row(0) = d.transpose() / dist;
  j(1, 0) = -d.z() * d.x() / (dist2 * rho);
  j(1, 1) = -d.z() * d.y() / (dist2 * rho);
  j(1, 2) = rho / dist2;
  j(2, 0) = -d.y() / rho2;
  j(2, 1) = d.x() / rho2;
  j(2, 2) = 0.0;
  return j;
}

Eigen::Vector3d measurement_residual(const Eigen::Vector3d& z, const Eigen::Vector3d& h) {
  return Eigen::Vector3d(z.x() - h.x(), z.y() - h.y(), wrap_angle(z.z() - h.z()));
}

Eigen::Vector3d back_project(const Eigen::Vector3d& z, const Eigen::Vector3d& camera_world,
                             Eigen::Matrix3d* jacobian) {
  const double cv = std::cos(z.y()), sv = std::sin(z.y());
  const double ch = std::cos(z.z()), sh = std::sin(z.z());
  const Eigen::Vector3d u(cv * ch, cv * sh, sv);
  if (jacobian != nullptr) {
    jacobian->col(0) = u;
    jacobian->col(1) = z.x() * Eigen::Vector3d(-sv * ch, -sv * sh, cv);
    jacobian->col(2) = z.x() * Eigen::Vector3d(-cv * sh, cv * ch, 0.0);
  }
  return camera_world + z.x() * u;
}

}  // namespace msl::trajectory_estimator
