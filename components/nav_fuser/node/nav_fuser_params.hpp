// Parameters of the nav fuser process: the core's NavFuserParams plus frames and joint names, declared once
// for the YAML loader (config/nav_fuser.yaml). DDS-free, so tests check the shipped file.
#pragma once

#include <string>
#include <vector>

#include "msl/common/params.hpp"
#include "msl/nav_fuser/params.hpp"
#include "msl/robot_description/robot_description.hpp"

namespace msl::nav_fuser {

/// Frame ids written into /odom and /tf.
struct FrameParams {
  std::string world = "world";
  std::string base = "base_link";
  std::string kicker = "kicker";
  std::string camera = "camera";
};

/// JointState names of the three joints read from /robot/joint_states.
struct JointNameParams {
  std::string left_wheel = "left_wheel";
  std::string right_wheel = "right_wheel";
  std::string kicker = "kicker";
};

struct NavFuserNodeParams {
  NavFuserParams core;
  FrameParams frames;
  JointNameParams joints;
  bool publish_tf = true;               ///< /tf world->base_link->kicker->camera at every output
  bool publish_odom = true;             ///< /odom at every output
  std::vector<double> T_kicker_camera;  ///< YAML `camera.T_kicker_camera`; copied into core by finalize()
  std::string robot;  ///< robot description file or dataset folder: wheels, gyro noise, joint names, camera
                      ///< mount and (when it says) the start pose come from it instead of the keys here
};

/// Declares every key bound to *p (defaults: the structs').
void declare_parameters(params::ParameterSet& set, NavFuserNodeParams* p);
/// After loading: copies the vector-typed keys into the core struct, then applies `robot` when given (throws
/// robot_description::DescriptionError).
void finalize(NavFuserNodeParams* p);
/// What the nav fuser takes from a robot description: wheel geometry and encoders, gyro noise, joint names,
/// camera mount, and the start pose when the description has one.
void apply_robot(const robot_description::RobotDescription& robot, NavFuserNodeParams* p);

}  // namespace msl::nav_fuser
