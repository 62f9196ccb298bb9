// The robot a scenario simulates, as a robot description (config/robots form), so production nodes get the
// simulated robot without reading scenarios: `msl_scene_export SCENARIO --robot-description FILE`.
#pragma once

#include <cstdint>

#include "msl/robot_description/robot_description.hpp"
#include "msl/scene/scenario.hpp"

namespace msl::scene {

/// Wheels, IMU noise, camera intrinsics + mount and ball of `scenario`, starting at its initial pose;
/// `encoder_ticks_per_rev` is robot_sim's (the scenario leaves the encoders to it).
robot_description::RobotDescription robot_description(const Scenario& scenario,
                                                      std::uint32_t encoder_ticks_per_rev = 4096);

}  // namespace msl::scene
