// Measurement model: ball candidate (u, v, r) -> z = [dist, angv, angh] with covariance R_k (paper eq. 5, 6,
// 9), and the predicted measurement h(p) of a ball centre p (paper eq. 12, with the arcsin argument divided
// by the distance, not its square: the printed slip).
#pragma once

#include <optional>

#include <Eigen/Core>

#include "msl/geometry/camera_model.hpp"
#include "msl/geometry/pose.hpp"
#include "msl/trajectory_estimator/params.hpp"
#include "msl/trajectory_estimator/pose_bias.hpp"
#include "msl/trajectory_estimator/types.hpp"

namespace msl::trajectory_estimator {

/// Why a candidate gave no measurement.
enum class MeasurementStatus { kOk, kNonFinite, kBadRadius, kOutsideImage, kUndistortFailed, kBadPose };

/// Result of make_measurement: the measurement (status kOk) and whether a sigma had to be defaulted.
struct MeasurementResult {
  std::optional<Measurement> measurement;
  MeasurementStatus status = MeasurementStatus::kOk;
  bool sigma_defaulted = false;
};

/// Measurement of a candidate seen at stamp by a camera with pose T_world_camera. The centre may lie outside
/// the image by up to the radius (a ball cut by the border); further out is MeasurementStatus::kOutsideImage.
/// (u, v, r) is the least-squares circle through the ball's silhouette (the detector's output), whose centre
/// off the optical axis is not on the ray to the ball's centre (up to 2.5 mrad at 1.2-3 m). The model inverts
/// it (geometry::cone_of_outline_circle): the cone's axis rotated to world gives the elevation asin(d_z) and
/// azimuth atan2(d_y, d_x), its half-angle alpha the distance R / sin(alpha) (exact for a sphere; the paper's
/// eq. 6 uses the ray through (u, v) and the small-angle form R / delta-azimuth, available as
/// DistanceModel::kPaperSmallAngle). R_k = G diag(sc^2, sc^2, sr^2) G^T
/// with G = dz/d(u, v, r) by central differences, plus the camera pose noise of params; sigma_dist therefore
/// grows as d^2 sigma_r / (f R).
/// camera_yaw_rate_radps: the camera's yaw rate at the stamp; with params.stamp_sigma_s it adds the azimuth
/// error of a stamp off the exposure while the camera turns. pose_bias: the camera pose's flight-constant
/// error (a robot of a team), added to R_k as D Sigma D^T and kept on the measurement for the fits' S terms.
MeasurementResult make_measurement(const BallCandidate& candidate, TimeNs stamp,
                                   const geometry::PinholeCamera& camera,
                                   const geometry::Pose3& T_world_camera, const MeasurementParams& params,
                                   double ball_radius_m, double camera_yaw_rate_radps = 0.0,
                                   const PoseBias& pose_bias = {});

/// Covariance a stamp error of stamp_sigma_s adds to the measurement of a ball at p_world moving at v_world
/// seen from camera_world: J J^T sigma^2 with J = dh/dp v [m^2, rad^2].
Eigen::Matrix3d stamp_covariance(const Eigen::Vector3d& p_world, const Eigen::Vector3d& v_world,
                                 const Eigen::Vector3d& camera_world, double stamp_sigma_s);

/// h(p): predicted measurement [m, rad, rad] of a ball centre p_world seen from camera_world (paper eq. 12).
Eigen::Vector3d measurement_function(const Eigen::Vector3d& p_world, const Eigen::Vector3d& camera_world);

/// dh/dp (3x3) at p_world.
Eigen::Matrix3d measurement_jacobian(const Eigen::Vector3d& p_world, const Eigen::Vector3d& camera_world);

/// z - h with the azimuth difference wrapped to (-pi, pi].
Eigen::Vector3d measurement_residual(const Eigen::Vector3d& z, const Eigen::Vector3d& h);

/// Ball centre in world of a measurement z seen from camera_world; optional Jacobian d(point)/dz.
Eigen::Vector3d back_project(const Eigen::Vector3d& z, const Eigen::Vector3d& camera_world,
                             Eigen::Matrix3d* jacobian = nullptr);

/// Angle wrapped to (-pi, pi].
double wrap_angle(double a);

}  // namespace msl::trajectory_estimator
