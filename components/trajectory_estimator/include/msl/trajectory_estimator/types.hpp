// Basic data types of the trajectory estimator core. Frames: world (field centre, x towards the opponent
// goal, z up). Ball states are [x, y, z, vx, vy, vz] of the ball centre in world [m, m/s].
#pragma once

#include <Eigen/Core>

#include "msl/common/time.hpp"

namespace msl::trajectory_estimator {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// One ball candidate of the detector in the distorted image.
struct BallCandidate {
  double u_px = 0.0;             ///< circle centre, u right [px]
  double v_px = 0.0;             ///< circle centre, v down [px]
  double radius_px = 0.0;        ///< apparent radius [px]
  double sigma_center_px = 0.5;  ///< 1-sigma of u and v [px] (<= 0 or non-finite: parameter default)
  double sigma_radius_px = 0.5;  ///< 1-sigma of the radius [px] (<= 0 or non-finite: parameter default)
  double score = 1.0;            ///< detector confidence, higher is better (used to bound candidates)
};

/// Measurement z = [dist, angv, angh] (paper eq. 9) in the world-aligned frame centred on the camera:
/// dist = |p - c| [m], angv = asin((p_z - c_z) / dist) elevation [rad], angh = atan2(p_y - c_y, p_x - c_x)
/// azimuth [rad] in (-pi, pi].
struct Measurement {
  TimeNs stamp = 0;                                           ///< image stamp [ns]
  Eigen::Vector3d z = Eigen::Vector3d::Zero();                ///< [m, rad, rad]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();   ///< R_k [m^2, rad^2]
  Eigen::Vector3d camera_position = Eigen::Vector3d::Zero();  ///< camera optical centre in world [m]
  Eigen::Vector3d point = Eigen::Vector3d::Zero();            ///< back-projected ball centre in world [m]
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();            ///< distorted candidate centre [px]
  double radius_px = 0.0;                                     ///< candidate radius [px]
};

/// A state estimate at a time: mean and covariance (same units as the state, row/col order x,y,z,vx,vy,vz).
struct StateEstimate {
  TimeNs stamp = 0;
  Vector6d state = Vector6d::Zero();
  Matrix6d covariance = Matrix6d::Identity();
};

}  // namespace msl::trajectory_estimator
