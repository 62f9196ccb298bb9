// Starting one child process (POSIX): its own process group, stdin from /dev/null, stdout and stderr to
// pipes, default signal handling. DDS-free.
#pragma once

#include <string>

#include "msl/launcher/command.hpp"

namespace msl::launcher {

struct Spawned {
  int pid = -1;        ///< also the process group id; -1 = failed (see error)
  int stdout_fd = -1;  ///< read ends, non-blocking, close-on-exec
  int stderr_fd = -1;
  std::string error;  ///< why it could not start (exec, chdir, fork, pipe)
};

/// fork + exec of command.argv[0] with the launcher's environment plus command.env. The child gets a clean
/// signal mask and SIG_DFL for the signals the launcher blocks or ignores (the mask survives exec, so without
/// this a child would never see SIGINT), and SIGTERM if the launcher dies. Reports exec failures
/// synchronously.
Spawned spawn_process(const Command& command);

}  // namespace msl::launcher
