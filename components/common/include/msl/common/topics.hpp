// Every topic of the system with its QoS, declared once (ARCHITECTURE.md "Processes and topics"). DDS-free.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace msl {

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };

/// QoS of one endpoint, in ROS 2 terms (keep-last history).
struct Qos {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  std::uint32_t depth = 10;
};

/// ROS 2 presets (rmw_qos_profile_*): sensor data, reliable default, latched (transient local), tf.
namespace qos {
constexpr Qos sensor_data(std::uint32_t depth = 5) {
  return {Reliability::kBestEffort, Durability::kVolatile, depth};
}
constexpr Qos reliable(std::uint32_t depth = 10) {
  return {Reliability::kReliable, Durability::kVolatile, depth};
}
constexpr Qos latched(std::uint32_t depth = 1) {
  return {Reliability::kReliable, Durability::kTransientLocal, depth};
}
constexpr Qos tf() { return {Reliability::kReliable, Durability::kVolatile, 100}; }
}  // namespace qos

/// A topic: ROS name (relative to the node namespace) and the QoS its publisher offers.
struct TopicSpec {
  const char* name;
  Qos qos;
};

namespace topics {
constexpr TopicSpec kImageRaw{"/camera/image_raw", qos::sensor_data(1)};
constexpr TopicSpec kCameraInfo{"/camera/camera_info", qos::latched()};
constexpr TopicSpec kJointStates{"/robot/joint_states", qos::sensor_data(50)};
constexpr TopicSpec kImu{"/robot/imu", qos::sensor_data(50)};
constexpr TopicSpec kOdom{"/odom", qos::reliable(10)};
constexpr TopicSpec kTf{"/tf", qos::tf()};
constexpr TopicSpec kBallCandidates{"/ball/candidates", qos::reliable(10)};
constexpr TopicSpec kBallTracks{"/ball/tracks", qos::reliable(10)};
constexpr TopicSpec kBallMarkers{"/ball/markers", qos::reliable(1)};
// Best effort: a team estimator takes the next frame rather than a retransmission over the wifi.
constexpr TopicSpec kBallObservations{"/ball/observations", qos::sensor_data(10)};
constexpr TopicSpec kTeamBallTracks{"/team/ball/tracks", qos::reliable(10)};
constexpr TopicSpec kTeamBallMarkers{"/team/ball/markers", qos::reliable(1)};
constexpr TopicSpec kBallTruth{"/sim/ball_truth", qos::reliable(50)};
constexpr TopicSpec kRobotTruth{"/sim/robot_truth", qos::reliable(50)};  // nav_msgs/Odometry, simulation only
constexpr TopicSpec kDiagnostics{"/diagnostics", qos::reliable(10)};
}  // namespace topics

/// rmw's graph topic (rmw_dds_common/ParticipantEntitiesInfo), a raw DDS name outside rt/. Every participant
/// of ours publishes it and reads it, as every ROS 2 participant does: its acknowledgements tell a writer
/// that the participant has processed our discovery announcements (see the player).
constexpr const char* kGraphTopic = "ros_discovery_info";
constexpr Qos kGraphQos = qos::latched(1);

/// What one node executable publishes and subscribes with its default topic names (ROS names, relative to
/// its namespace; "*" = any topic, for the recorder and the player): its least-privilege DDS Security
/// permissions (msl-keystore). Every node also publishes /diagnostics, and every participant publishes and
/// reads ros_discovery_info; both are added by node_permissions_topics.
struct NodeEndpoints {
  const char* executable;  ///< e.g. "msl_camera_driver"
  const char* node_name;   ///< its default node.name, e.g. "camera_driver"
  std::vector<std::string> publishes;
  std::vector<std::string> subscribes;
};
/// Every msl executable that joins DDS.
const std::vector<NodeEndpoints>& node_endpoints();
/// The entry of `executable` (a name or a path ending in it); nullptr if it is not ours.
const NodeEndpoints* node_endpoints_of(const std::string& executable);
/// DDS topic names a node in `ns` publishes (`publish`) or subscribes, with /diagnostics and
/// ros_discovery_info.
std::vector<std::string> node_permission_topics(const NodeEndpoints& node, const std::string& ns,
                                                bool publish);

/// ROS name under a namespace: ("/robot1", "/odom") -> "/robot1/odom"; ("", "/odom") -> "/odom".
std::string qualified_name(const std::string& ns, const std::string& ros_name);

/// DDS topic name of a ROS topic: "rt" + qualified ROS name (ROS 2 rmw convention).
std::string dds_topic_name(const std::string& ns, const std::string& ros_name);

}  // namespace msl
