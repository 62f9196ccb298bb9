#include "msl/geometry/sphere_outline.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace msl::geometry {

void tangent_basis(const Eigen::Vector3d& axis, Eigen::Vector3d* e1, Eigen::Vector3d* e2) {
  Eigen::Vector3d t = Eigen::Vector3d::UnitX() - axis * axis.x();
  *e1 = t.norm() > 1e-6 ? t.normalized() : axis.unitOrthogonal();
  *e2 = axis.cross(*e1);
}

std::optional<ImageCircle> cone_outline_circle(const PinholeCamera& camera, const Eigen::Vector3d& axis,
                                               double half_angle_rad, int points) {
  const Eigen::Vector3d a = axis.normalized();
  Eigen::Vector3d e1, e2;
  tangent_basis(a, &e1, &e2);
  const double ca = std::cos(half_angle_rad), sa = std::sin(half_angle_rad);
  constexpr int kMaxPoints = 128;
  const int n = std::clamp(points, 3, kMaxPoints);
  std::array<Eigen::Vector2d, kMaxPoints> px;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * M_PI * i / n;
    const auto q = camera.project(ca * a + sa * (std::cos(phi) * e1 + std::sin(phi) * e2), 1e-3);
    if (!q) return std::nullopt;
    px[static_cast<std::size_t>(i)] = *q;
    mean += *q;
  }
  mean /= n;
  // Kasa fit on centred coordinates (well conditioned): x^2 + y^2 = 2 a x + 2 b y + c.
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d d = px[static_cast<std::size_t>(i)] - mean;
    const Eigen::Vector3d row(2 * d.x(), 2 * d.y(), 1.0);
    ata += row * row.transpose();
    atb += row * d.squaredNorm();
  }
  const Eigen::Vector3d s = ata.ldlt().solve(atb);
  const double r2 = s(2) + s(0) * s(0) + s(1) * s(1);
  if (!s.allFinite() || !(r2 > 0)) return std::nullopt;
  return ImageCircle{mean.x() + s(0), mean.y() + s(1), std::sqrt(r2)};
}

std::optional<ImageCone> approximate_cone_of_circle(const PinholeCamera& camera, const ImageCircle& circle) {
  if (!std::isfinite(circle.u) || !std::isfinite(circle.v) || !(circle.radius > 0.0)) return std::nullopt;
  const Eigen::Vector2d centre(circle.u, circle.v);
  const auto ray = camera.pixel_to_ray(centre);
  if (!ray) return std::nullopt;
  ImageCone cone;
  cone.axis = ray->normalized();
  double alpha = 0.0;
  const Eigen::Vector2d offsets[4] = {
      {circle.radius, 0.0}, {-circle.radius, 0.0}, {0.0, circle.radius}, {0.0, -circle.radius}};
  for (const auto& o : offsets) {
    const auto edge = camera.pixel_to_ray(centre + o);
    if (!edge) return std::nullopt;
    alpha += std::atan2(cone.axis.cross(*edge).norm(), cone.axis.dot(*edge));
  }
  cone.half_angle_rad = 0.25 * alpha;
  if (!(cone.half_angle_rad > 1e-9 && cone.half_angle_rad < 1.5)) return std::nullopt;
  return cone;
}

std::optional<ImageCone> cone_of_outline_circle(const PinholeCamera& camera, const ImageCircle& circle,
                                                int points, int iterations) {
  auto start = approximate_cone_of_circle(camera, circle);
  if (!start) return std::nullopt;
  ImageCone cone = *start;
  const Eigen::Vector2d target(circle.u, circle.v);
  for (int it = 0; it < iterations; ++it) {
    const auto outline = cone_outline_circle(camera, cone.axis, cone.half_angle_rad, points);
    const auto axis_px = camera.project(cone.axis, 1e-3);
    if (!outline || !axis_px) return std::nullopt;
    // Move the axis by the centre's miss and scale the half-angle by the radius's: the map from cone to
    // outline circle is the identity plus a small (second order in the half-angle) term.
    const auto axis = camera.pixel_to_ray(*axis_px + target - Eigen::Vector2d(outline->u, outline->v));
    if (!axis) return std::nullopt;
    cone.axis = axis->normalized();
    cone.half_angle_rad = std::atan(std::tan(cone.half_angle_rad) * circle.radius / outline->radius);
    if (!(cone.half_angle_rad > 0.0 && cone.half_angle_rad < 1.5)) return std::nullopt;
  }
  return cone;
}

}  // namespace msl::geometry
