// Basic data types of the trajectory estimator core. Frames: world (field centre, x towards the opponent
// goal, z up). Ball states are [x, y, z, vx, vy, vz] of the ball centre in world [m, m/s].
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "msl/common/time.hpp"

namespace msl::trajectory_estimator {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
/// Flight state with the drag coefficient: [x, y, z, vx, vy, vz, cd] (cd dimensionless).
using Vector7d = Eigen::Matrix<double, 7, 1>;
using Matrix7d = Eigen::Matrix<double, 7, 7>;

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
  double stamp_sigma_s =
      0.0;  ///< 1-sigma of the stamp against the true exposure time [s] (see stamp_covariance)
  /// The flight-constant camera pose error this measurement shares with its robot's others (pose_bias.hpp):
  /// its source (-1 = none), covariance over [x, y, yaw], and D Sigma D^T, which covariance includes.
  int pose_source = -1;
  Eigen::Matrix3d pose_bias_covariance = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d pose_bias_z_covariance = Eigen::Matrix3d::Zero();
};

/// A state estimate at a time: mean and covariance (same units as the state, row/col order x,y,z,vx,vy,vz).
struct StateEstimate {
  TimeNs stamp = 0;
  Vector6d state = Vector6d::Zero();
  Matrix6d covariance = Matrix6d::Identity();
};

/// A flight estimate: state [p; v; cd] at a time and its 7x7 covariance. A drag coefficient that is not
/// estimated (ballistic model, or drag with a known Cd) has zero variance and no correlation.
struct FlightEstimate {
  TimeNs stamp = 0;
  Vector7d state = Vector7d::Zero();
  Matrix7d covariance = Matrix7d::Identity();
  /// Position/velocity part (the marginal: cd's uncertainty is in the correlations, not added here).
  StateEstimate kinematic() const {
    StateEstimate e;
    e.stamp = stamp;
    e.state = state.head<6>();
    e.covariance = covariance.topLeftCorner<6, 6>();
    return e;
  }
  double drag_coefficient() const { return state[6]; }
  double drag_coefficient_sigma() const { return covariance(6, 6) > 0.0 ? std::sqrt(covariance(6, 6)) : 0.0; }
};

}  // namespace msl::trajectory_estimator
