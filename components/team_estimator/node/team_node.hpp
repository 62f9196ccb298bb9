// DDS adapter of the team estimator: each configured robot's /ball/observations and /camera/camera_info
// (under its namespace) into TeamFusion, the fused tracks out on /team/ball/tracks and /team/ball/markers.
#pragma once

#include <msl_msgs/msg/BallObservationArrayPubSubTypes.h>
#include <msl_msgs/msg/BallTrackArrayPubSubTypes.h>
#include <visualization_msgs/msg/MarkerArrayPubSubTypes.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "estimator_params.hpp"
#include "msl/common/node.hpp"
#include "msl/team_estimator/team_fusion.hpp"
#include "msl/trajectory_estimator/motion_model.hpp"
#include "team_params.hpp"

namespace msl::team_estimator {

class TeamNode {
 public:
  TeamNode(runtime::Node& node, const trajectory_estimator::EstimatorParams& core,
           const TeamNodeParams& settings);
  std::string summary() const;

 private:
  void on_observations(const std::string& robot, const msl_msgs::msg::BallObservationArray& msg);
  void release(bool flush);
  void publish(const trajectory_estimator::FrameOutput& out);

  runtime::Node& node_;
  trajectory_estimator::EstimatorParams core_;
  TeamNodeParams settings_;
  TeamFusion fusion_;
  trajectory_estimator::MotionModel marker_model_;
  std::map<std::string, geometry::PinholeCamera> cameras_;  // by robot, from its camera_info
  std::optional<TimeNs> newest_;                            // newest team-clock stamp received
  std::chrono::steady_clock::time_point last_arrival_;
  std::shared_ptr<runtime::Publisher<msl_msgs::msg::BallTrackArrayPubSubType>> tracks_pub_;
  std::shared_ptr<runtime::Publisher<visualization_msgs::msg::MarkerArrayPubSubType>> markers_pub_;
};

}  // namespace msl::team_estimator
