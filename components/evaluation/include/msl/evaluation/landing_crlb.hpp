// Cramer-Rao lower bound of the predicted landing point after the first frames of a flight: the best any
// unbiased estimator can do from those measurements, given the true trajectory, the camera poses and the
// pixel noise. The end-to-end tests judge the estimator's landing error against it. DDS-free.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "msl/common/time.hpp"
#include "msl/geometry/camera_model.hpp"
#include "msl/geometry/pose.hpp"
#include "msl/trajectory_estimator/params.hpp"
#include "msl/trajectory_estimator/types.hpp"

namespace msl::evaluation {

/// One frame in which the ball is seen: its true image circle and the true camera pose.
struct CrlbFrame {
  TimeNs stamp = 0;
  geometry::Pose3 camera_pose;  ///< T_world_camera
  double u_px = 0.0, v_px = 0.0, radius_px = 0.0;
  int robot = 0;  ///< whose camera, for a team (index into robot_pose_covariance)
  const geometry::PinholeCamera* camera = nullptr;  ///< this frame's camera model; null: landing_crlb's
};

struct LandingCrlb {
  int measurements = 0;
  trajectory_estimator::Matrix6d state_covariance;    ///< bound on the state at the first frame
  Eigen::Vector2d landing = Eigen::Vector2d::Zero();  ///< true first floor contact (x, y) [m]
  Eigen::Matrix2d landing_covariance = Eigen::Matrix2d::Zero();
  double landing_sigma_m = 0.0;         ///< sqrt(trace): RMS of the landing-point error at the bound [m]
  double drag_coefficient_sigma = 0.0;  ///< bound on Cd when it is estimated (prior included), else 0
};

/// Bound from the frames (at least 3) for the true state at frames.front().stamp, with centre and radius
/// noise sigmas [px], the measurement model of make_measurement and the motion model of `params`. With the
/// drag model and estimate_drag_coefficient the drag coefficient is a 7th unknown whose prior
/// (drag_coefficient_sigma) is the only information beyond the frames, as in the estimator; the landing
/// covariance then carries Cd's uncertainty. None if the information matrix is singular or the model
/// predicts no floor contact.
/// A team: frames of several robots (each frame's camera, or the one given), each robot's world pose off by
/// an error constant over the flight with covariance robot_pose_covariance[robot] over [x, y, yaw]
/// (pose_bias.hpp; missing or zero: none). Those errors are unknowns with that prior, so the bound is the
/// state's marginal over them.
std::optional<LandingCrlb> landing_crlb(const std::vector<CrlbFrame>& frames,
                                        const trajectory_estimator::Vector6d& state_at_first,
                                        const geometry::PinholeCamera& camera,
                                        const trajectory_estimator::EstimatorParams& params,
                                        double centre_sigma_px, double radius_sigma_px,
                                        const std::vector<Eigen::Matrix3d>& robot_pose_covariance = {});

}  // namespace msl::evaluation
