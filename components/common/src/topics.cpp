#include "msl/common/topics.hpp"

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

}  // namespace msl
