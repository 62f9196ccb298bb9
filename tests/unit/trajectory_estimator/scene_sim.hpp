// Synthetic scene for the trajectory estimator tests and benchmarks: a camera on a (possibly moving) robot
// near our goal, kicked balls with known trajectories, and detector candidates with Gaussian pixel noise.
// Defaults follow the issue: f = 554 px, 640x480, 30 fps, pixel sigma 0.5 px, lobs of 8.6-9.5 m/s at 17-46
// deg.
#pragma once

#include <optional>
#include <random>
#include <vector>

#include "msl/geometry/camera_model.hpp"
#include "msl/geometry/pose.hpp"
#include "msl/geometry/pose_history.hpp"
#include "msl/trajectory_estimator/measurement.hpp"
#include "msl/trajectory_estimator/motion_model.hpp"
#include "msl/trajectory_estimator/params.hpp"
#include "msl/trajectory_estimator/types.hpp"

namespace msl::trajectory_estimator::sim {

constexpr double kFps = 30.0;
constexpr TimeNs kFramePeriodNs = 33'333'333;
constexpr double kPixelSigma = 0.5;
constexpr double kBallRadius = 0.11;

/// f = 554 px, 640x480, mild radial-tangential distortion.
geometry::PinholeCamera default_camera();
/// Aerial camera in the kicker frame: 0.15 m forward, 0.6 m high, pitched up 10 deg.
geometry::Pose3 default_mount();

/// Robot driving straight at constant speed along its heading while the upper body turns at a constant rate.
struct RobotMotion {
  geometry::PlanarPose start{-10.5, -1.0, 0.0};  ///< near our goal, facing the field
  double speed_mps = 0.0;
  double kicker_angle0_rad = 0.0;
  double kicker_rate_radps = 0.0;
  geometry::Pose3 mount = default_mount();

  geometry::PlanarPose robot_at(double t_s) const;
  double kicker_at(double t_s) const { return kicker_angle0_rad + kicker_rate_radps * t_s; }
  geometry::Pose3 camera_pose(double t_s) const;
};

/// Static robot near our goal, and the moving one of the issue (1 m/s along +y, upper body turning 0.5
/// rad/s).
RobotMotion static_robot();
RobotMotion moving_robot();

/// A kicked ball: state at the kick time t0 (seconds on the scene clock), true motion model (ballistic or
/// drag).
struct Kick {
  Vector6d x0 = Vector6d::Zero();
  double t0_s = 0.0;
  MotionModelType model = MotionModelType::kBallistic;
  PhysicsParams physics{};

  /// True state at scene time t (no bounce; valid before the first contact).
  Vector6d at(double t_s) const;
  /// First floor contact time (scene clock) and point.
  double impact_time() const;
  Eigen::Vector2d impact_point() const;
};

/// Lob of speed [m/s] and elevation [deg] with a given landing target (x, y) on the floor, ball centre at
/// radius.
Kick make_lob(double speed_mps, double elevation_deg, const Eigen::Vector2d& landing, double t0_s = 0.0);
/// Random lob of the envelope (8.6-9.5 m/s, 17-46 deg) landing 3-4.5 m in front of the static robot.
Kick random_lob(std::mt19937& rng);

/// Detector output for a ball centre in world seen by camera pose T_world_camera: the least-squares circle of
/// the projected silhouette (geometry::cone_outline_circle, as the detector reports it); Gaussian noise
/// sigma_px on u, v and r. None if not visible.
std::optional<BallCandidate> render(const Eigen::Vector3d& ball_world, const geometry::Pose3& T_world_camera,
                                    const geometry::PinholeCamera& camera, std::mt19937* rng,
                                    double sigma_px = kPixelSigma);

/// One observed flight: measurements (from noisy candidates) and the true states at their stamps.
struct Observation {
  std::vector<Measurement> measurements;
  std::vector<Vector6d> truth;                  ///< true state at each measurement stamp
  std::vector<geometry::Pose3> true_poses;      ///< true camera pose at each stamp
  std::vector<BallCandidate> clean_candidates;  ///< noise-free candidates (for R_k at the truth)
};

/// Options of observe().
struct ObserveOptions {
  int max_measurements = 40;
  double first_frame_delay_s = 0.02;  ///< first image after the kick [s]
  double pixel_sigma_px = kPixelSigma;
  double pose_position_sigma_m = 0.0;  ///< noise on the pose samples given to the estimator
  double pose_heading_sigma_rad = 0.0;
  bool use_pose_history = false;  ///< poses sampled at 200 Hz (+ noise) and interpolated at image stamps
  /// Exposures happen uniformly within +- this of the stamp (a driver's stamp jitter; the estimator's default
  /// stamp_sigma_s = 0.6 ms models +-1 ms) [s]
  double stamp_jitter_s = 0.001;
};

/// Frames at 30 fps from the kick until the ball lands or leaves the image (after it was seen) or
/// max_measurements are collected.
Observation observe(const Kick& kick, const RobotMotion& robot, const geometry::PinholeCamera& camera,
                    const MeasurementParams& mparams, const ObserveOptions& options, std::mt19937* rng);

/// Nanoseconds of a scene time (scene clock starts at 1 s so stamps are positive).
inline TimeNs stamp_of(double t_s) { return from_seconds(1.0 + t_s); }

/// CRLB of the state at t_ref = first measurement: inverse of sum H_k^T R_k^-1 H_k, H_k = dh/dp [I3, t_k I3],
/// R_k from the noise-free candidates at the truth (ballistic truth).
Matrix6d crlb(const Observation& obs, const geometry::PinholeCamera& camera,
              const MeasurementParams& mparams);

}  // namespace msl::trajectory_estimator::sim
