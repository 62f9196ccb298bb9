// Data association of the multi-target manager as pure functions of predictions and measurements: the
// innovation (one definition, shared with the EKF update and its gate), the gates of tracks without a fit
// and of static clutter, and the gated global assignment.
#pragma once

#include <cstddef>
#include <deque>
#include <vector>

#include <Eigen/Core>

#include "msl/trajectory_estimator/params.hpp"
#include "msl/trajectory_estimator/types.hpp"

namespace msl::trajectory_estimator {

/// Innovation of a measurement z (covariance r) against a predicted measurement h with H P H^T = hph.
/// y = z - h, azimuth wrapped; the distance row is compared in inverse-distance space (y0 = (z0 - h0) z0 /
/// h0, its H row scaled by (z0 / h0)^2), because the apparent radius (~ 1/d) is what carries Gaussian noise.
/// S = D hph D + r with D = diag((z0 / h0)^2, 1, 1); nis = y^T S^-1 y (infinite when S is not positive).
struct Innovation {
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  double nis = 0.0;
  double distance_row_scale = 1.0;  ///< (z0 / h0)^2, the factor of the distance row of H
};
Innovation innovation(const Eigen::Vector3d& z, const Eigen::Matrix3d& r, const Eigen::Vector3d& h,
                      const Eigen::Matrix3d& hph);

/// Predicted measurement of one track in one frame (from its fit or filter, at the image stamp).
struct TrackPrediction {
  std::size_t track = 0;                          ///< index of the track in the caller's list
  Eigen::Vector3d h = Eigen::Vector3d::Zero();    ///< [m, rad, rad]
  Eigen::Matrix3d hph = Eigen::Matrix3d::Zero();  ///< H P H^T
};

/// Gated global nearest neighbour (Hungarian on the NIS, chi-square(3) gate): per measurement the index into
/// predictions, or -1.
std::vector<int> associate_predicted(const std::vector<TrackPrediction>& predictions,
                                     const std::vector<Measurement>& measurements, double gate_nis);

/// Gate of a track without a fit, on its recent measurements (oldest first): the bearing extrapolated at the
/// last two measurements' angular rate, an angular gate (tentative_gate_sigma_rad + half the predicted
/// motion) and a range-ratio gate; cost in (0, 2], or negative when outside.
double unfitted_cost(const std::deque<Measurement>& recent, const Measurement& m,
                     const TrackerParams& params);

/// Gate of static clutter: the measurement agrees with the world point `point` (mean of n back-projected
/// measurements) seen from where the camera is now, chi-square(3) at gate_nis with the measurement noise,
/// the mean's noise and a bearing slack for camera pose drift; cost in (0, 1], or negative when outside.
double static_cost(const Eigen::Vector3d& point, std::size_t n, const Measurement& m, double pose_sigma_rad,
                   double gate_nis);

/// Minimum-cost assignment of rows to columns; negative (or non-finite) entries are forbidden. Per row the
/// column or -1.
std::vector<int> assign(const Eigen::MatrixXd& cost);

}  // namespace msl::trajectory_estimator
