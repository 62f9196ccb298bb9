#include "msl/launcher/command.hpp"

#include <cmath>

namespace msl::launcher {

Command build_command(const Deployment& d, const ProcessSpec& p) {
  Command c;
  c.argv.push_back(p.resolved_executable.empty() ? p.executable : p.resolved_executable);
  if (!p.config.empty()) {
    c.argv.push_back("--config");
    c.argv.push_back(p.config);
  }
  auto set = [&c](const std::string& key, const std::string& value) {
    c.argv.push_back("--set");
    c.argv.push_back(key + "=" + value);
  };
  if (p.node_options) {
    set("node.domain_id", std::to_string(d.domain_id));
    if (!d.ns.empty()) set("node.namespace", d.ns);
    // msl nodes build their transports in code unless told to take the XML profile.
    if (!d.dds_profile.empty()) set("node.transport", "profile");
  }
  for (const auto& [key, value] : p.params) set(key, value);
  c.argv.insert(c.argv.end(), p.args.begin(), p.args.end());

  c.env["ROS_DOMAIN_ID"] = std::to_string(d.domain_id);
  if (!d.dds_profile.empty()) c.env["FASTRTPS_DEFAULT_PROFILES_FILE"] = d.dds_profile;
  if (d.security.enabled) {
    c.env["ROS_SECURITY_ENABLE"] = "true";
    c.env["ROS_SECURITY_KEYSTORE"] = d.security.keystore;
    c.env["ROS_SECURITY_STRATEGY"] = d.security.strategy;
  }
  for (const auto& [k, v] : d.env) c.env[k] = v;
  for (const auto& [k, v] : p.env) c.env[k] = v;
  c.working_dir = p.working_dir;
  return c;
}

std::optional<double> parse_duration(const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  const std::string unit = text.substr(used);
  double scale = 0;
  if (unit.empty() || unit == "s")
    scale = 1;
  else if (unit == "ms")
    scale = 1e-3;
  else if (unit == "m" || unit == "min")
    scale = 60;
  else if (unit == "h")
    scale = 3600;
  else
    return std::nullopt;
  if (!std::isfinite(value) || value < 0) return std::nullopt;
  return value * scale;
}

std::string shell_quote(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    if (!out.empty()) out += ' ';
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                         "_-./=:,+@%") == std::string::npos;
    if (plain) {
      out += a;
      continue;
    }
    out += '\'';
    for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

}  // namespace msl::launcher
