// YAML keys of the trajectory estimator (config/trajectory_estimator.yaml), bound to the core's
// EstimatorParams and the node's own settings. The only place that maps configuration to the core struct.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "msl/common/params.hpp"
#include "msl/trajectory_estimator/params.hpp"

namespace msl::trajectory_estimator {

/// Node-only settings: where poses and the camera model come from, what to publish.
struct EstimatorNodeParams {
  std::string pose_source = "tf";  ///< tf (world->base_link->kicker->camera) | odom (+ fixed extrinsics)
  std::string world_frame = "world";
  std::string camera_frame = "camera";
  double max_pose_wait_s = 0.06;  ///< a frame waits this long for the pose at its stamp [s]
  double pose_lead_s =
      0.0;  ///< a frame goes once the newest pose is this close to its stamp (extrapolated) [s]
  double pose_max_gap_s = 0.1;             ///< pose history: max gap between bracketing samples [s]
  double pose_max_extrapolation_s = 0.02;  ///< pose history: max extrapolation past the newest pose [s]
  /// Robot description file or dataset folder: the camera mount, the kicker joint's name, the camera model
  /// before camera_info and the ball, instead of the keys below.
  std::string robot;
  /// pose_source odom: the kicker joint in /robot/joint_states (camera = base * Rz(kicker) * mount, eq. 1).
  std::string kicker_joint = "kicker";
  /// Camera -> kicker extrinsic for pose_source odom: x, y, z [m], roll, pitch, yaw [rad] (z-y-x), optical
  /// frame. Default: the default robot's (config/robots/default.yaml), 0.2 m forward, 0.7 m up, 12 deg up.
  std::vector<double> camera_in_kicker{0.2, 0.0, 0.7, -1.3613568165555772, 0.0, -1.5707963267948966};
  /// From `robot`: the mount as a row-major 4x4 (wins over camera_in_kicker).
  std::optional<std::array<double, 16>> T_kicker_camera;
  /// Intrinsics fx, fy, cx, cy [px] used until /camera/camera_info arrives (empty: wait for camera_info).
  std::vector<double> fallback_intrinsics{};
  std::vector<double> fallback_distortion{0.0, 0.0, 0.0, 0.0, 0.0};
  int marker_points = 30;  ///< points on each predicted-trajectory LINE_STRIP
  /// /ball/observations (every processed frame's candidates with the camera's world pose, for a team
  /// estimator). The pose covariance is the robot's self-localisation error (constant over a flight, a few cm
  /// and a few tenths of a degree) plus the estimator's pose noise.
  bool publish_observations = true;
  double localisation_position_sigma_m = 0.05;    ///< per axis [m]
  double localisation_heading_sigma_rad = 0.005;  ///< about the vertical; roll and pitch from the mount [rad]
  std::string motion_model = "drag";
  std::string distance_model = "exact_sphere";
  std::string ekf_variant = "initial_state";
};

/// Declares the keys of the estimation itself (measurement, physics, ml, ekf, tracker and the model choices,
/// bound to `node`'s strings): what the team estimator shares with the robot's.
void declare_estimator_core_params(params::ParameterSet& set, EstimatorParams* core,
                                   EstimatorNodeParams* node);
/// Declares every key; enum-valued keys are strings bound to `node`, applied by finish_estimator_params.
void declare_estimator_params(params::ParameterSet& set, EstimatorParams* core, EstimatorNodeParams* node);
/// Copies the string-valued choices into the core struct (after loading) and applies `robot` when given
/// (throws robot_description::DescriptionError).
void finish_estimator_params(EstimatorNodeParams* node, EstimatorParams* core);

/// The camera pose sigmas a robot puts on /ball/observations: its self-localisation and the estimator's own
/// pose noise, per axis [m] and about the vertical [rad]. msl-eval gives a team dataset's robots the same.
struct ObservationPoseSigmas {
  double position_m = 0.0;
  double heading_rad = 0.0;
};
ObservationPoseSigmas observation_pose_sigmas(const EstimatorNodeParams& node, const MeasurementParams& m);

}  // namespace msl::trajectory_estimator
