// ROS 2 message definitions in `ros2msg` form (rosbag2's MCAP schema encoding): the .msg text of a type
// followed by every type it depends on, each after a line of 80 '=' and "MSG: pkg/Type" (the name as the
// fields write it, as rosbag2 does; readers such as @foxglove/rosmsg match it literally). The texts come
// from our IDL (idl/<pkg>/msg/*.idl, converted field for field: ROS types, array forms, constants, defaults)
// and, for msl_msgs, from its .msg files; the build generates the built-in table from them. DDS-free.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace msl::recorder {

/// "sensor_msgs::msg::dds_::Image_" -> "sensor_msgs/msg/Image"; "" when the name is not a ROS 2 DDS type
/// name.
std::string ros_type_from_dds(const std::string& dds_type);
/// "sensor_msgs/msg/Image" -> "sensor_msgs::msg::dds_::Image_"; "" when not "pkg/msg/Type".
std::string dds_type_from_ros(const std::string& ros_type);

/// Converts IDL text (the subset rosidl and our idl/ use: modules, structs, `X_Constants` modules, @default,
/// sequence<T[, N]>, T name[N], string[<N>]) to .msg texts, one per struct, keyed "pkg/msg/Name".
/// Throws std::runtime_error naming `source` and the token on anything it does not understand.
std::map<std::string, std::string> idl_to_msg(const std::string& idl, const std::string& source);

/// The non-primitive field types a .msg text refers to, as "pkg/msg/Type" (`package` resolves bare names).
std::vector<std::string> msg_dependencies(const std::string& msg_text, const std::string& package);

/// A set of .msg definitions.
class MessageDefinitions {
 public:
  /// The definitions generated at build time from idl/ (every type this project's IDL declares).
  static MessageDefinitions builtin();

  void add(const std::string& ros_type, std::string msg_text) { msgs_[ros_type] = std::move(msg_text); }
  bool contains(const std::string& ros_type) const { return msgs_.count(ros_type) > 0; }
  const std::map<std::string, std::string>& all() const { return msgs_; }

  /// The complete ros2msg definition of `ros_type` as rosbag2 writes it: each type's dependencies in sorted
  /// order, depth first, each once; std::nullopt when it or a dependency is unknown (the first unknown one in
  /// `*missing`).
  std::optional<std::string> ros2msg(const std::string& ros_type, std::string* missing = nullptr) const;

 private:
  std::map<std::string, std::string> msgs_;
};

}  // namespace msl::recorder
