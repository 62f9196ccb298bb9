// Offline run of a team dataset (msl-eval on a DATASET.md team folder): every robot's pipeline alone
// (run_dataset on its folder, the ball truth from the top moved to its clock), then the team estimator's
// core (TeamFusion) on what each robot's estimator would publish on /ball/observations: each processed
// frame's candidates with the fused camera pose and the robot's pose covariance. DDS-free.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "msl/dataset/team.hpp"
#include "msl/evaluation/offline_metrics.hpp"
#include "msl/evaluation/offline_run.hpp"
#include "msl/team_estimator/team_fusion.hpp"

namespace msl::evaluation {

struct TeamOfflineConfig {
  /// Every robot's pipeline; its nav parameters get each robot's own sensor files (apply_dataset).
  OfflineConfig robot;
  /// latency, timeout and the team's estimation; robots and clock offsets come from team.yaml.
  team_estimator::TeamParams team;
  /// [x, y, yaw] covariance each robot's observations carry (trajectory estimator's localisation sigmas
  /// plus its pose noise, as its node puts on /ball/observations) [m^2, m^2, rad^2].
  Eigen::Matrix3d pose_covariance = Eigen::Matrix3d::Zero();
};

struct TeamRunResult {
  dataset::TeamLayout layout;
  std::vector<RunResult> robots;  ///< each robot alone, on its own clock
  /// The fused track: one record per frame the team estimator got (team clock), with that robot's
  /// candidates and the team's outputs; frame_robot[i] is frames[i]'s robot (index into robots).
  RunResult team;
  std::vector<int> frame_robot;
  team_estimator::TeamCounters counters;
  TimeNs frame_period = 0;  ///< the first robot's camera period: frames after a kick are counted in it
};

/// Throws DatasetError (a bad team.yaml or robot folder, named).
TeamRunResult run_team_dataset(const std::string& root, const TeamOfflineConfig& config);

/// Metrics of each robot alone and of the team (frames counted as camera periods).
struct TeamMetrics {
  std::vector<Metrics> robots;
  Metrics team;
};
TeamMetrics compute_team_metrics(const TeamRunResult& run, double match_radius_m = 1.0);

/// Per flight of the team's truth: each robot alone and the fused track (frames to confirm, landing error at
/// 5 / 10 / 20 frames and on the last frame), as a text table.
std::string team_comparison(const TeamRunResult& run, const TeamMetrics& metrics);
/// The landing-point error [m] of a flight `frames` frames after the kick (the nearest prediction at or
/// before it); none without one.
std::optional<double> error_at_frames(const FlightResult& flight, int frames);

}  // namespace msl::evaluation
