// Human-readable views of a deployment: the plan (--dry-run) and the live status table. DDS-free.
#pragma once

#include <string>

#include "msl/launcher/deployment.hpp"
#include "msl/launcher/supervisor.hpp"

namespace msl::launcher {

/// Start order with each process's exact command line, environment additions, dependencies, respawn and stop
/// policy, then the stop order.
std::string format_plan(const Deployment& deployment);

/// One row per process (start order): state, pid, uptime, restarts, health, detail, as of `now`.
std::string format_status_table(const Supervisor& supervisor, TimePoint now);

}  // namespace msl::launcher
