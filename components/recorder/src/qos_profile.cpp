#include "msl/recorder/qos_profile.hpp"

#include <yaml-cpp/yaml.h>

#include <sstream>
#include <stdexcept>

namespace msl::recorder {

std::string offered_qos_profiles_yaml(const std::vector<OfferedQos>& profiles) {
  if (profiles.empty()) return "[]";
  std::ostringstream os;
  const char* infinite = "\n    sec: 2147483647\n    nsec: 4294967295\n";
  for (const auto& p : profiles) {
    os << "- history: " << (p.depth > 0 ? 1 : 3) << "\n"
       << "  depth: " << p.depth << "\n"
       << "  reliability: " << (p.reliability == Reliability::kReliable ? 1 : 2) << "\n"
       << "  durability: " << (p.durability == Durability::kTransientLocal ? 1 : 2) << "\n"
       << "  deadline:" << infinite << "  lifespan:" << infinite << "  liveliness: 1\n"
       << "  liveliness_lease_duration:" << infinite << "  avoid_ros_namespace_conventions: false\n";
  }
  return os.str();
}

namespace {
int enum_value(const YAML::Node& n, const char* key, const std::vector<std::string>& names) {
  const YAML::Node v = n[key];
  if (!v) return 0;
  const std::string s = v.as<std::string>();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (s == names[i]) return static_cast<int>(i);
  try {
    return std::stoi(s);
  } catch (const std::exception&) {
    throw std::runtime_error(std::string("offered_qos_profiles: bad ") + key + " '" + s + "'");
  }
}
}  // namespace

std::vector<OfferedQos> parse_offered_qos_profiles(const std::string& yaml) {
  std::vector<OfferedQos> out;
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(std::string("offered_qos_profiles: ") + e.what());
  }
  if (!root || root.IsNull()) return out;
  if (!root.IsSequence()) throw std::runtime_error("offered_qos_profiles: not a YAML list");
  for (const auto& n : root) {
    OfferedQos q;
    const int rel = enum_value(n, "reliability", {"system_default", "reliable", "best_effort", "unknown"});
    const int dur = enum_value(n, "durability", {"system_default", "transient_local", "volatile", "unknown"});
    q.reliability = rel == 2 ? Reliability::kBestEffort : Reliability::kReliable;
    q.durability = dur == 1 ? Durability::kTransientLocal : Durability::kVolatile;
    if (n["depth"]) q.depth = n["depth"].as<std::uint32_t>();
    out.push_back(q);
  }
  return out;
}

Qos adapted_qos(const std::vector<OfferedQos>& profiles, std::uint32_t depth) {
  Qos q{Reliability::kReliable, Durability::kTransientLocal, depth};
  if (profiles.empty()) return Qos{Reliability::kReliable, Durability::kVolatile, depth};
  for (const auto& p : profiles) {
    if (p.reliability != Reliability::kReliable) q.reliability = Reliability::kBestEffort;
    if (p.durability != Durability::kTransientLocal) q.durability = Durability::kVolatile;
  }
  return q;
}

}  // namespace msl::recorder
