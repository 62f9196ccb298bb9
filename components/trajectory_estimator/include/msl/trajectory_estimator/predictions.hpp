// Predictions from a state estimate: first floor impact, goal-line crossing, apex. Covariances by linearising
// the prediction in the state (central differences through the motion model), so they hold for every motion
// model.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "msl/trajectory_estimator/motion_model.hpp"
#include "msl/trajectory_estimator/types.hpp"

namespace msl::trajectory_estimator {

/// First floor contact (ball centre at z = ball radius) after the estimate's stamp.
struct ImpactPrediction {
  TimeNs stamp = 0;                                      ///< time of contact [ns]
  Eigen::Vector2d point = Eigen::Vector2d::Zero();       ///< contact point x, y in world [m]
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< of (x, y) [m^2]
  double time_sigma_s = 0.0;                             ///< 1-sigma of the contact time [s]
  Vector6d state = Vector6d::Zero();                     ///< state at contact, before the bounce
};

/// Crossing of the plane x = goal_x_m before the first floor contact.
struct GoalCrossing {
  TimeNs stamp = 0;                                      ///< crossing time [ns]
  double y_m = 0.0;                                      ///< world y at the crossing [m]
  double z_m = 0.0;                                      ///< ball centre height at the crossing [m]
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< of (y, z) [m^2]
  double time_sigma_s = 0.0;                             ///< 1-sigma of the crossing time [s]
  bool in_goal = false;                                  ///< |y| < half width and z < height
};

/// Highest point of the current flight segment (only while still rising).
struct ApexPrediction {
  TimeNs stamp = 0;                                 ///< time of the apex [ns]
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< ball centre at the apex, world [m]
  double height_sigma_m = 0.0;                      ///< 1-sigma of the apex height [m]
};

/// First floor impact within horizon_s of estimate.stamp, or none.
std::optional<ImpactPrediction> predict_floor_impact(const StateEstimate& estimate, const MotionModel& model,
                                                     double horizon_s);

/// Goal-line crossing (plane x = goal_x_m) before the first floor contact and within horizon_s, or none.
/// floor_time_s: the first floor contact from the estimate's stamp when the caller has it (none: no contact
/// within horizon_s), so it is not searched again.
std::optional<GoalCrossing> predict_goal_crossing(
    const StateEstimate& estimate, const MotionModel& model, double goal_x_m, double goal_half_width_m,
    double goal_height_m, double horizon_s, const std::optional<std::optional<double>>& floor_time_s = {});

/// Apex (v_z = 0) within horizon_s if the ball is still rising, or none.
std::optional<ApexPrediction> predict_apex(const StateEstimate& estimate, const MotionModel& model,
                                           double horizon_s);

}  // namespace msl::trajectory_estimator
