// Every topic of the system with its QoS, declared once (ARCHITECTURE.md "Processes and topics"). DDS-free.
#pragma once

#include <cstdint>
#include <string>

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
constexpr TopicSpec kBallTruth{"/sim/ball_truth", qos::reliable(50)};
constexpr TopicSpec kRobotTruth{"/sim/robot_truth", qos::reliable(50)};  // nav_msgs/Odometry, simulation only
constexpr TopicSpec kDiagnostics{"/diagnostics", qos::reliable(10)};
}  // namespace topics

/// ROS name under a namespace: ("/robot1", "/odom") -> "/robot1/odom"; ("", "/odom") -> "/odom".
std::string qualified_name(const std::string& ns, const std::string& ros_name);

/// DDS topic name of a ROS topic: "rt" + qualified ROS name (ROS 2 rmw convention).
std::string dds_topic_name(const std::string& ns, const std::string& ros_name);

}  // namespace msl
