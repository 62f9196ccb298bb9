// Writes a scenario as a dataset folder in the DATASET.md (ASL/EuRoC + joints) layout: cam0 PNGs, imu0 with
// noise, joints0, robot.yaml and ball0/robot0 ground truth; or several robots' as a team dataset.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "msl/common/time.hpp"
#include "msl/scene/scene.hpp"

namespace msl::scene {

/// What export_dataset wrote.
struct ExportSummary {
  std::size_t frames = 0;
  std::size_t imu_samples = 0;
  std::size_t joint_samples = 0;
};

/// Renders and writes `duration_s` seconds (<= 0: the scenario duration) into `out_dir` (created). Stamps are
/// time_zero_ns + scenario time. IMU noise: white noise of the spec's densities plus bias random walks,
/// seeded from the scenario seed. Throws std::runtime_error when a file cannot be written.
/// `ball_truth` false: no ball<N>/data.csv (a team's robot folder; the truth is at the team's top).
ExportSummary export_dataset(const SceneSimulator& sim, const std::string& out_dir, double duration_s = 0.0,
                             TimeNs time_zero_ns = 0, bool ball_truth = true);

/// One robot of a team export.
struct TeamExportRobot {
  std::string name;            ///< its folder (robot1)
  const SceneSimulator* sim;   ///< its scenario: every robot's must fly the same balls (extends)
  TimeNs clock_offset_ns = 0;  ///< its clock - team clock: its files' stamps are team time plus this
};
/// A team dataset (DATASET.md "Team datasets"): team.yaml, one dataset folder per robot (stamps on its
/// clock) and the ball truth once at the top (team clock). Throws std::runtime_error when the scenarios fly
/// different balls or a file cannot be written.
std::vector<ExportSummary> export_team_dataset(const std::vector<TeamExportRobot>& robots,
                                               const std::string& out_dir, double duration_s = 0.0,
                                               TimeNs time_zero_ns = 0);

}  // namespace msl::scene
