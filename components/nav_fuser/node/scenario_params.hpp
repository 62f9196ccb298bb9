// Core parameters from a shared scenario (config/scenarios/*.yaml): so the fuser starts where robot_sim's
// robot starts and uses the mount the synthetic camera renders with.
#pragma once

#include "msl/nav_fuser/params.hpp"
#include "msl/scene/scenario.hpp"

namespace msl::nav_fuser {

/// Sets initial pose, wheel radius / separation, gyro noise and random walk, and T_kicker_camera.
void apply_scenario(const scene::Scenario& scenario, NavFuserParams* p);

}  // namespace msl::nav_fuser
