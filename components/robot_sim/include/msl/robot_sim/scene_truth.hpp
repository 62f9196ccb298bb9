// Adapter from the shared synthetic scene (msl::scene, config/scenarios/*.yaml) to the simulator's truth: the
// camera renderer and robot_sim then describe one robot on one timeline (ns since scenario time zero).
#pragma once

#include <memory>

#include "msl/robot_sim/sensors.hpp"
#include "msl/scene/scene.hpp"

namespace msl::robot_sim {

/// Robot truth of a scene at t (scene::RobotTruth mapped; distance_m stays 0).
RobotTruth robot_truth(const scene::SceneSimulator& scene, TimeNs t);

/// A TruthFunction reading a shared scene.
TruthFunction scene_truth(std::shared_ptr<const scene::SceneSimulator> scene);

/// SensorParams from the scenario's IMU spec (noise densities, random walk) and the given encoder resolution.
SensorParams sensor_params_from(const scene::Scenario& scenario, std::uint32_t encoder_ticks_per_rev);

}  // namespace msl::robot_sim
