// False-positive tests of the multi-target manager (paper section 3.1: "eliminate erroneous measures of balls
// that appear in the public, by analysing its dynamic related to the robot motion"). Pure functions of a
// track's measurements or fit and the tracker parameters; each verdict carries the tested value and its limit
// so a rejection can be explained.
#pragma once

#include <vector>

#include "msl/geometry/pose.hpp"
#include "msl/trajectory_estimator/ml_estimator.hpp"
#include "msl/trajectory_estimator/motion_model.hpp"
#include "msl/trajectory_estimator/params.hpp"
#include "msl/trajectory_estimator/types.hpp"

namespace msl::trajectory_estimator {

/// Why a track was rejected as a false positive.
enum class RejectReason { kNone, kOutsideField, kStatic, kMovesWithCamera, kNotBallistic };
const char* to_string(RejectReason reason);

/// A rejection verdict: reason (kNone = passed), the value of the deciding test and its limit.
struct Rejection {
  RejectReason reason = RejectReason::kNone;
  double value = 0.0;  ///< e.g. image spread [px], distance beyond the field [m], speed [m/s], chi2 [-]
  double limit = 0.0;
  bool wait = false;  ///< not rejected, but no fit should be tried yet (undecided; see reject_unfitted)
  explicit operator bool() const { return reason != RejectReason::kNone; }
};

/// Tests on measurements before any fit (N >= 3): locked to the camera (image spread below
/// camera_locked_max_px while the camera moved or turned: moves with the camera; while it stood and the
/// world-point test agrees: static; else wait until the camera has moved enough to tell),
/// outside the field (mean back-projected point beyond field + margin or above max_height_m), static in the
/// world (every measurement agrees with the mean back-projected point, chi-square 3N - 3 at
/// static_probability with static_gate_pose_sigma_rad bearing slack).
Rejection reject_unfitted(const std::vector<Measurement>& measurements, const geometry::Pose3& camera_now,
                          const geometry::Pose3& camera_at_first, const TrackerParams& params);

/// Tests on a usable fit: the trajectory leaves the field (at the first or last measurement), is slower than
/// min_speed_mps or its velocity is not significant (chi-square 3, 99 %): static; a rolling fit in the air:
/// not ballistic.
Rejection reject_fitted(const StateEstimate& fit_at_first, double span_s, const MotionModel& model,
                        bool rolling, const TrackerParams& params, double ball_radius_m);

}  // namespace msl::trajectory_estimator
