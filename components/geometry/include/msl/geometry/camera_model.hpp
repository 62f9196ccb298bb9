// Pinhole camera with OpenCV radial-tangential ("plumb_bob") distortion, implemented with Eigen only.
// Frames: camera optical frame, z forward, x right, y down. Pixels: u right, v down, origin at the centre of
// the top-left pixel (OpenCV convention).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace msl::geometry {

/// Intrinsics in pixels (OpenCV K matrix without skew) and the image size in pixels.
struct CameraIntrinsics {
  double fx_px = 554.0;  ///< focal length along u [px]
  double fy_px = 554.0;  ///< focal length along v [px]
  double cx_px = 320.0;  ///< principal point u [px]
  double cy_px = 240.0;  ///< principal point v [px]
  int width_px = 640;    ///< image width [px]
  int height_px = 480;   ///< image height [px]
};

/// OpenCV radial-tangential distortion coefficients (k1, k2, p1, p2, k3), dimensionless, on normalised
/// coordinates.
struct RadTanDistortion {
  double k1 = 0.0;
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  double k3 = 0.0;
};

/// Pinhole camera model with radial-tangential distortion. Copyable value type, no state besides parameters.
class PinholeCamera {
 public:
  PinholeCamera() = default;
  PinholeCamera(const CameraIntrinsics& intrinsics, const RadTanDistortion& distortion);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const RadTanDistortion& distortion() const { return distortion_; }

  /// Applies the distortion to undistorted normalised coordinates (x/z, y/z). Optional 2x2 Jacobian
  /// d(out)/d(in).
  Eigen::Vector2d distort_normalized(const Eigen::Vector2d& xn, Eigen::Matrix2d* jacobian = nullptr) const;

  /// Undistorted normalised coordinates (x/z, y/z) of a distorted pixel, by Newton iteration on the
  /// distortion (same result as cv::undistortPoints without R/P, converged to 1e-12). None if it does not
  /// converge or the input is not finite.
  std::optional<Eigen::Vector2d> undistort_normalized(const Eigen::Vector2d& pixel) const;

  /// Undistorted pixel (the ideal pinhole pixel with the same K), or none (see undistort_normalized).
  std::optional<Eigen::Vector2d> undistort_pixel(const Eigen::Vector2d& pixel) const;

  /// Unit bearing vector in the camera optical frame through a distorted pixel, or none.
  std::optional<Eigen::Vector3d> pixel_to_ray(const Eigen::Vector2d& pixel) const;

  /// Distorted pixel of a 3-D point in the camera optical frame [m]; none if the point is not in front of the
  /// camera (z <= min_depth_m), not finite, or so far off-axis that the distortion overflows. The pixel may
  /// lie outside the image (see in_image).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera, double min_depth_m = 1e-6) const;

  /// True if the pixel lies inside the image, at least margin_px from its border.
  bool in_image(const Eigen::Vector2d& pixel, double margin_px = 0.0) const;

 private:
  CameraIntrinsics intrinsics_{};
  RadTanDistortion distortion_{};
};

/// The camera of a sensor_msgs/CameraInfo, or none and why.
struct CameraFromInfo {
  std::optional<PinholeCamera> camera;
  std::string reason;  ///< empty when camera is set
};

/// Checks a CameraInfo's fields as a node receives them: size 1..16384 px, K (row-major 3x3) finite with
/// fx, fy > 0, D finite, distortion model plumb_bob (or empty, or rational_polynomial whose terms past the
/// fifth are zero: then it is plumb_bob). Missing D terms are zero.
CameraFromInfo camera_from_info(std::uint32_t width, std::uint32_t height, const std::array<double, 9>& k,
                                const std::vector<double>& d, const std::string& distortion_model);

}  // namespace msl::geometry
