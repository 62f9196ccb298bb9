// A team dataset (DATASET.md "Team datasets"): one single-robot dataset per robot, named by the robot's
// namespace, on one shared clock, with the ball ground truth once at the top:
//   <team>/team.yaml   robots: [robot1, robot2]; optional clock_offset_ns: {robot2: 3000000}
//   <team>/robot1/ ... <team>/ball0/data.csv
// A folder without team.yaml is a team of one: the folder itself, named by its folder name.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "msl/common/time.hpp"
#include "msl/dataset/dataset.hpp"

namespace msl::dataset {

inline constexpr const char* kTeamFile = "team.yaml";

struct TeamRobot {
  std::string name;            ///< its folder and namespace without the '/' (robot1)
  std::string root;            ///< its dataset folder
  TimeNs clock_offset_ns = 0;  ///< robot clock - team clock: its files' stamps less this are team time
};

struct TeamLayout {
  std::string root;
  bool team = false;  ///< team.yaml found (else a single-robot folder, a team of one)
  std::vector<TeamRobot> robots;
  std::string truth_root;  ///< where ball<N>/data.csv are (the top; the robot's own folder for a team of one)
};

/// True when `root` holds team.yaml.
bool is_team_dataset(const std::string& root);
/// The layout of `root`. Throws DatasetError naming team.yaml and the key for bad YAML, an unknown key, no
/// robot, a name that is not a plain folder name, a robot listed twice, a robot folder that does not exist,
/// or a clock offset of a robot not listed.
TeamLayout read_team(const std::string& root);
/// Writes root/team.yaml (root created); offsets of 0 are left out. Throws DatasetError when it cannot.
void write_team_yaml(const std::string& root, const std::vector<TeamRobot>& robots,
                     const std::string& comment = "");

}  // namespace msl::dataset
