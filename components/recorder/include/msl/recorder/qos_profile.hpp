// rosbag2's `offered_qos_profiles` channel metadata: a YAML list of the QoS each publisher offered, in the
// Humble format (integer rmw enums: reliability 1 reliable / 2 best effort; durability 1 transient local /
// 2 volatile; history 1 keep last / 3 unknown). DDS-free.
#pragma once

#include <string>
#include <vector>

#include "msl/common/topics.hpp"

namespace msl::recorder {

/// What one publisher offers. depth 0 = unknown (DDS discovery does not carry the history depth).
struct OfferedQos {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  std::uint32_t depth = 0;
};

/// The metadata value for a list of publishers.
std::string offered_qos_profiles_yaml(const std::vector<OfferedQos>& profiles);
/// Parses it back (Humble integers or Iron+ strings); throws std::runtime_error on malformed YAML.
std::vector<OfferedQos> parse_offered_qos_profiles(const std::string& yaml);
/// The QoS a subscriber should request to match all of them (rosbag2's adaptation): reliable only when every
/// publisher is reliable, transient local only when every publisher is; `depth` as given.
Qos adapted_qos(const std::vector<OfferedQos>& profiles, std::uint32_t depth);

}  // namespace msl::recorder
