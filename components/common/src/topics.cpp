#include "msl/common/topics.hpp"

#include <algorithm>

namespace msl {

std::string qualified_name(const std::string& ns, const std::string& ros_name) {
  std::string prefix = ns;
  while (!prefix.empty() && prefix.back() == '/') prefix.pop_back();
  if (!prefix.empty() && prefix.front() != '/') prefix.insert(prefix.begin(), '/');
  const std::string name = (!ros_name.empty() && ros_name.front() == '/') ? ros_name : "/" + ros_name;
  return prefix + name;
}

std::string dds_topic_name(const std::string& ns, const std::string& ros_name) {
  return "rt" + qualified_name(ns, ros_name);
}

const std::vector<NodeEndpoints>& node_endpoints() {
  using namespace topics;
  static const std::vector<NodeEndpoints> table = {
      {"msl_camera_driver", "camera_driver", {kImageRaw.name, kCameraInfo.name}, {}},
      {"msl_ball_detector",
       "ball_detector",
       {kBallCandidates.name, "/ball/debug_image"},
       {kImageRaw.name, kCameraInfo.name}},
      {"msl_nav_fuser", "nav_fuser", {kOdom.name, kTf.name}, {kJointStates.name, kImu.name}},
      {"msl_trajectory_estimator",
       "trajectory_estimator",
       {kBallTracks.name, kBallMarkers.name, kBallObservations.name},
       {kBallCandidates.name, kCameraInfo.name, kTf.name, kOdom.name, kJointStates.name}},
      // Under namespace "" (the robots' topics are named with their namespaces: /robot1/ball/observations).
      {"msl_team_estimator", "team_estimator", {kTeamBallTracks.name, kTeamBallMarkers.name}, {"*"}},
      {"msl_robot_sim", "robot_sim", {kJointStates.name, kImu.name, kBallTruth.name, kRobotTruth.name}, {}},
      {"msl_sim_report", "sim_report", {}, {kBallTruth.name, kBallCandidates.name, kBallTracks.name}},
      {"msl_recorder", "recorder", {}, {"*"}},
      {"msl_player", "player", {"*"}, {}},
      {"msl-launch", "msl_launch", {}, {kDiagnostics.name}},
      {"msl_probe_pub", "probe_pub", {"*"}, {}},
      {"msl_probe_sub", "probe_sub", {}, {"*"}},
  };
  return table;
}

const NodeEndpoints* node_endpoints_of(const std::string& executable) {
  const std::string base = executable.substr(executable.find_last_of('/') + 1);
  for (const NodeEndpoints& n : node_endpoints())
    if (base == n.executable) return &n;
  return nullptr;
}

std::vector<std::string> node_permission_topics(const NodeEndpoints& node, const std::string& ns,
                                                bool publish) {
  std::vector<std::string> out;
  for (const std::string& t : publish ? node.publishes : node.subscribes)
    out.push_back(t == "*" ? "*" : dds_topic_name(ns, t));
  if (publish) out.push_back(dds_topic_name(ns, topics::kDiagnostics.name));
  out.push_back("ros_discovery_info");  // the ROS 2 graph (rmw_dds_common), published and read by every node
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace msl
