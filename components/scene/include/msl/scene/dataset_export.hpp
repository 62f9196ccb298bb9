// Writes a scenario as a dataset folder in the DATASET.md (ASL/EuRoC + joints) layout: cam0 PNGs, imu0 with
// noise, joints0, robot.yaml and ball0/robot0 ground truth.
#pragma once

#include <cstddef>
#include <string>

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
ExportSummary export_dataset(const SceneSimulator& sim, const std::string& out_dir, double duration_s = 0.0,
                             TimeNs time_zero_ns = 0);

}  // namespace msl::scene
