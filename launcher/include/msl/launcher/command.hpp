// What exactly is executed for a process: argv and the environment it gets. DDS-free, no system calls.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "msl/launcher/deployment.hpp"

namespace msl::launcher {

struct Command {
  std::vector<std::string> argv;           ///< argv[0] = the resolved executable
  std::map<std::string, std::string> env;  ///< set on top of the launcher's own environment
  std::string working_dir;                 ///< "" = the launcher's
};

/// argv = executable, [--config FILE], [--set node.domain_id=N --set node.namespace=NS
/// [--set node.transport=profile]] (node_options), --set key=value per param, then args (last, so they win).
/// env = ROS_DOMAIN_ID, FASTRTPS_DEFAULT_PROFILES_FILE (dds_profile), the deployment's environment, then the
/// process's env (later wins).
Command build_command(const Deployment& deployment, const ProcessSpec& process);

/// `10s`, `500ms`, `2m`, `1h`, `1.5` (seconds) -> seconds; nullopt when malformed or negative.
std::optional<double> parse_duration(const std::string& text);

/// A command line as a shell would read it (for the plan and logs).
std::string shell_quote(const std::vector<std::string>& argv);

}  // namespace msl::launcher
