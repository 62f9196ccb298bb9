// YAML keys of the team estimator (config/team_estimator.yaml) beside the estimation keys it shares with the
// robots' (estimator_params.hpp); DDS-free, so msl-eval reads the same file for a team dataset.
#pragma once

#include <string>
#include <vector>

#include "msl/common/params.hpp"
#include "msl/team_estimator/team_fusion.hpp"

namespace msl::team_estimator {

/// Node settings (config/team_estimator.yaml) beside the estimation keys it shares with the robots'.
struct TeamNodeParams {
  std::vector<std::string> robots{"/robot1", "/robot2"};  ///< namespaces whose observations are fused
  std::vector<double> clock_offsets_s;  ///< per robot (robot clock - team clock) [s]; [] = all 0
  double latency_s = 0.1;               ///< frames wait this long (image stamps) for other robots' [s]
  double robot_timeout_s = 1.0;         ///< a robot silent this long is dropped from the fusion [s]
  std::string world_frame = "world";
  int marker_points = 30;
};

void declare_team_params(params::ParameterSet& set, TeamNodeParams* team);
/// TeamParams from the settings; throws std::invalid_argument naming the key for a bad robot list.
TeamParams team_params(const TeamNodeParams& team, const trajectory_estimator::EstimatorParams& core);

}  // namespace msl::team_estimator
