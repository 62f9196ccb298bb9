#include "msl/geometry/camera_model.hpp"

#include <cmath>
#include <string>

#include <Eigen/LU>

namespace msl::geometry {

PinholeCamera::PinholeCamera(const CameraIntrinsics& intrinsics, const RadTanDistortion& distortion)
    : intrinsics_(intrinsics), distortion_(distortion) {}

Eigen::Vector2d PinholeCamera::distort_normalized(const Eigen::Vector2d& xn,
                                                  Eigen::Matrix2d* jacobian) const {
  const RadTanDistortion& d = distortion_;
  const double x = xn.x();
  const double y = xn.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  const Eigen::Vector2d out(x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
                            y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y);
  if (jacobian != nullptr) {
    // d(radial)/d(r2) times d(r2)/dx = 2x.
    const double dradial_dr2 = d.k1 + r2 * (2.0 * d.k2 + 3.0 * d.k3 * r2);
    const double drx = dradial_dr2 * 2.0 * x;
    const double dry = dradial_dr2 * 2.0 * y;
    (*jacobian)(0, 0) = radial + x * drx + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
    (*jacobian)(0, 1) = x * dry + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    (*jacobian)(1, 0) = y * drx + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    (*jacobian)(1, 1) = radial + y * dry + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
  }
  return out;
}

std::optional<Eigen::Vector2d> PinholeCamera::undistort_normalized(const Eigen::Vector2d& pixel) const {
  if (!pixel.allFinite()) return std::nullopt;
  const Eigen::Vector2d xd((pixel.x() - intrinsics_.cx_px) / intrinsics_.fx_px,
                           (pixel.y() - intrinsics_.cy_px) / intrinsics_.fy_px);
  Eigen::Vector2d xn = xd;
  constexpr int kMaxIterations = 20;
  for (int i = 0; i < kMaxIterations; ++i) {
    Eigen::Matrix2d jac;
    const Eigen::Vector2d err = distort_normalized(xn, &jac) - xd;
    if (err.squaredNorm() < 1e-24) return xn;
    const double det = jac.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-9) return std::nullopt;
    xn -= jac.inverse() * err;
    if (!xn.allFinite() || xn.squaredNorm() > 1e4) return std::nullopt;
  }
  const Eigen::Vector2d err = distort_normalized(xn) - xd;
  if (err.squaredNorm() < 1e-18) return xn;
  return std::nullopt;
}

std::optional<Eigen::Vector2d> PinholeCamera::undistort_pixel(const Eigen::Vector2d& pixel) const {
  const auto xn = undistort_normalized(pixel);
  if (!xn) return std::nullopt;
  return Eigen::Vector2d(intrinsics_.fx_px * xn->x() + intrinsics_.cx_px,
                         intrinsics_.fy_px * xn->y() + intrinsics_.cy_px);
}

std::optional<Eigen::Vector3d> PinholeCamera::pixel_to_ray(const Eigen::Vector2d& pixel) const {
  const auto xn = undistort_normalized(pixel);
  if (!xn) return std::nullopt;
  return Eigen::Vector3d(xn->x(), xn->y(), 1.0).normalized();
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& p_camera,
                                                      double min_depth_m) const {
  if (!p_camera.allFinite() || p_camera.z() <= min_depth_m) return std::nullopt;
  const Eigen::Vector2d xn(p_camera.x() / p_camera.z(), p_camera.y() / p_camera.z());
  const Eigen::Vector2d xd = distort_normalized(xn);
  const Eigen::Vector2d pixel(intrinsics_.fx_px * xd.x() + intrinsics_.cx_px,
                              intrinsics_.fy_px * xd.y() + intrinsics_.cy_px);
  // Far off-axis points overflow the distortion polynomial.
  if (!pixel.allFinite()) return std::nullopt;
  return pixel;
}

bool PinholeCamera::in_image(const Eigen::Vector2d& pixel, double margin_px) const {
  return pixel.allFinite() && pixel.x() >= -0.5 + margin_px && pixel.y() >= -0.5 + margin_px &&
         pixel.x() <= intrinsics_.width_px - 0.5 - margin_px &&
         pixel.y() <= intrinsics_.height_px - 0.5 - margin_px;
}

CameraFromInfo camera_from_info(std::uint32_t width, std::uint32_t height, const std::array<double, 9>& k,
                                const std::vector<double>& d, const std::string& distortion_model) {
  constexpr std::uint32_t kMaxSidePx = 16384;
  CameraFromInfo out;
  if (width == 0 || height == 0 || width > kMaxSidePx || height > kMaxSidePx) {
    out.reason = "image size " + std::to_string(width) + "x" + std::to_string(height) + " outside 1.." +
                 std::to_string(kMaxSidePx);
    return out;
  }
  for (const double v : k) {
    if (!std::isfinite(v)) {
      out.reason = "K is not finite";
      return out;
    }
  }
  if (!(k[0] > 0 && k[4] > 0)) {
    out.reason = "K has fx or fy <= 0";
    return out;
  }
  const std::string& m = distortion_model;
  if (!(m.empty() || m == "plumb_bob" || m == "rational_polynomial")) {
    out.reason = "distortion model '" + m + "' is not plumb_bob";
    return out;
  }
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!std::isfinite(d[i])) {
      out.reason = "D is not finite";
      return out;
    }
    if (i >= 5 && d[i] != 0.0) {
      out.reason = "D has non-zero terms past the fifth (" + m + ")";
      return out;
    }
  }
  std::array<double, 5> c{};
  for (std::size_t i = 0; i < d.size() && i < c.size(); ++i) c[i] = d[i];
  out.camera = PinholeCamera(
      CameraIntrinsics{k[0], k[4], k[2], k[5], static_cast<int>(width), static_cast<int>(height)},
      RadTanDistortion{c[0], c[1], c[2], c[3], c[4]});
  return out;
}

}  // namespace msl::geometry
