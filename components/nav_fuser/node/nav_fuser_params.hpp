// Parameters of the nav fuser process: the core's NavFuserParams plus frames and joint names, declared once
// for the YAML loader (config/nav_fuser.yaml). DDS-free, so tests check the shipped file.
#pragma once

#include <string>
#include <vector>

#include "msl/common/params.hpp"
#include "msl/nav_fuser/params.hpp"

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
  std::string scenario_path;  ///< non-empty: initial pose, wheel geometry, IMU noise and camera mount are
                              ///< taken from this scenario (the file robot_sim and the synthetic camera use)
};

/// Declares every key bound to *p (defaults: the structs').
void declare_parameters(params::ParameterSet& set, NavFuserNodeParams* p);
/// After loading: copies the vector-typed keys into the core struct.
void finalize(NavFuserNodeParams* p);

}  // namespace msl::nav_fuser
