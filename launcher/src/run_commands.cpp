// run_commands(): the --check-params runs, side by side, each bounded in time.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>

#include "msl/launcher/param_check.hpp"
#include "msl/launcher/spawn.hpp"

namespace msl::launcher {

std::vector<CheckRun> run_commands(const std::vector<Command>& commands, double timeout_s) {
  struct Child {
    Spawned spawned;
    bool done = false;
  };
  std::vector<CheckRun> runs(commands.size());
  std::vector<Child> children(commands.size());
  for (std::size_t i = 0; i < commands.size(); ++i) {
    children[i].spawned = spawn_process(commands[i]);
    if (children[i].spawned.pid < 0) {
      runs[i] = {-1, "cannot start: " + children[i].spawned.error};
      children[i].done = true;
    }
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  char buffer[4096];
  for (;;) {
    std::vector<pollfd> fds;
    std::vector<std::size_t> owner;
    for (std::size_t i = 0; i < children.size(); ++i) {
      for (int fd : {children[i].spawned.stdout_fd, children[i].spawned.stderr_fd}) {
        if (fd < 0) continue;
        fds.push_back({fd, POLLIN, 0});
        owner.push_back(i);
      }
    }
    if (fds.empty()) break;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    if (::poll(fds.data(), fds.size(), static_cast<int>(left.count())) < 0 && errno != EINTR) break;
    for (std::size_t k = 0; k < fds.size(); ++k) {
      if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Child& c = children[owner[k]];
      const ssize_t n = ::read(fds[k].fd, buffer, sizeof buffer);
      if (n > 0) {
        runs[owner[k]].output.append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
        ::close(fds[k].fd);
        (fds[k].fd == c.spawned.stdout_fd ? c.spawned.stdout_fd : c.spawned.stderr_fd) = -1;
      }
    }
  }
  for (std::size_t i = 0; i < children.size(); ++i) {
    Child& c = children[i];
    if (c.done) continue;
    for (int* fd : {&c.spawned.stdout_fd, &c.spawned.stderr_fd})
      if (*fd >= 0) ::close(*fd), *fd = -1;
    int status = 0;
    // Its pipes closed as it exited: give the exit itself until the deadline.
    pid_t done = ::waitpid(c.spawned.pid, &status, WNOHANG);
    while (done == 0 && std::chrono::steady_clock::now() < deadline) {
      ::usleep(2000);
      done = ::waitpid(c.spawned.pid, &status, WNOHANG);
    }
    if (done == 0) {  // still running after the deadline
      ::kill(-c.spawned.pid, SIGKILL);
      ::waitpid(c.spawned.pid, &status, 0);
      runs[i].exit_code = -1;
      runs[i].output += "\n(no answer within " + std::to_string(static_cast<int>(timeout_s)) + " s)";
      continue;
    }
    runs[i].exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  return runs;
}

}  // namespace msl::launcher
