// DDS adapter of the nav fuser: /robot/joint_states + /robot/imu in, /odom + /tf out (one of each per fused
// IMU sample, stamped with the IMU sample time), counters on /diagnostics. All core work is NavFuser's.
#pragma once

#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <sensor_msgs/msg/ImuPubSubTypes.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <tf2_msgs/msg/TFMessagePubSubTypes.h>

#include <memory>
#include <optional>
#include <vector>

#include "msl/common/node.hpp"
#include "msl/nav_fuser/nav_fuser.hpp"
#include "nav_fuser_params.hpp"

namespace msl::nav_fuser {

/// nav_msgs/Odometry of an output: pose in frames.world, twist in frames.base; 6x6 covariances with the
/// planar entries from the EKF (x, y, yaw; v, yaw rate) and 1e-9 on the constrained axes.
nav_msgs::msg::Odometry to_odometry(const NavOutput& o, const FrameParams& frames);
/// tf2_msgs/TFMessage of an output: world->base_link, base_link->kicker, kicker->camera.
tf2_msgs::msg::TFMessage to_tf(const NavOutput& o, const geometry::Pose3& T_kicker_camera,
                               const FrameParams& frames);
/// The three joints of a JointState by name; none if a name is missing or positions are short.
std::optional<JointSample> to_joint_sample(const sensor_msgs::msg::JointState& msg,
                                           const JointNameParams& names);

class NavFuserNode {
 public:
  NavFuserNode(runtime::Node& node, const NavFuserNodeParams& params);
  /// One line for the end of a run: samples received and fused per topic, rejections.
  std::string summary() const;

 private:
  void publish(const std::vector<NavOutput>& outputs);
  void update_diagnostics();

  runtime::Node& node_;
  NavFuserNodeParams params_;
  NavFuser fuser_;
  std::shared_ptr<runtime::Publisher<nav_msgs::msg::OdometryPubSubType>> odom_pub_;
  std::shared_ptr<runtime::Publisher<tf2_msgs::msg::TFMessagePubSubType>> tf_pub_;
  std::vector<NavOutput> outputs_;
  std::uint64_t malformed_joints_ = 0;
  std::uint64_t last_wheel_gated_ = 0;
};

}  // namespace msl::nav_fuser
