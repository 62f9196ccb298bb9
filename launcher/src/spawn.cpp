#include "msl/launcher/spawn.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <vector>

extern char** environ;

namespace msl::launcher {
namespace {

struct ChildError {
  int stage;  // 0 chdir, 1 exec
  int error;
};

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

}  // namespace

Spawned spawn_process(const Command& command) {
  Spawned result;
  if (command.argv.empty()) {
    result.error = "empty command";
    return result;
  }
  // Everything the child needs is built before fork: after fork only async-signal-safe calls are allowed
  // (the launcher has DDS threads).
  std::map<std::string, std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry = *e;
    const auto eq = entry.find('=');
    if (eq != std::string::npos) env[entry.substr(0, eq)] = entry.substr(eq + 1);
  }
  for (const auto& [k, v] : command.env) env[k] = v;
  std::vector<std::string> env_strings;
  for (const auto& [k, v] : env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = command.argv;
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  const char* working_dir = command.working_dir.empty() ? nullptr : command.working_dir.c_str();

  int out[2] = {-1, -1}, err[2] = {-1, -1}, report[2] = {-1, -1};
  if (pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0 || pipe2(report, O_CLOEXEC) != 0) {
    result.error = std::string("pipe: ") + std::strerror(errno);
    for (int* p : {out, err, report}) close_fd(p[0]), close_fd(p[1]);
    return result;
  }
  const int devnull = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the launcher died before prctl
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    for (int sig : {SIGINT, SIGTERM, SIGCHLD, SIGUSR1, SIGPIPE, SIGHUP, SIGQUIT}) ::signal(sig, SIG_DFL);
    if (devnull >= 0) ::dup2(devnull, 0);
    ::dup2(out[1], 1);
    ::dup2(err[1], 2);
    ChildError e{0, 0};
    if (working_dir && ::chdir(working_dir) != 0) {
      e.error = errno;
    } else {
      ::execve(argv[0], argv.data(), envp.data());
      e = {1, errno};
    }
    [[maybe_unused]] const auto n = ::write(report[1], &e, sizeof e);
    ::_exit(127);
  }
  if (devnull >= 0) ::close(devnull);
  close_fd(out[1]);
  close_fd(err[1]);
  close_fd(report[1]);
  if (pid < 0) {
    result.error = std::string("fork: ") + std::strerror(errno);
    close_fd(out[0]), close_fd(err[0]), close_fd(report[0]);
    return result;
  }
  ::setpgid(pid, pid);  // also here, so signalling the group works even before the child ran
  ChildError e{};
  ssize_t n;
  do n = ::read(report[0], &e, sizeof e);
  while (n < 0 && errno == EINTR);
  close_fd(report[0]);
  if (n == static_cast<ssize_t>(sizeof e)) {
    result.error = std::string(e.stage == 0 ? "chdir " + command.working_dir : "exec " + command.argv[0]) +
                   ": " + std::strerror(e.error);
    ::waitpid(pid, nullptr, 0);
    close_fd(out[0]), close_fd(err[0]);
    return result;
  }
  for (int fd : {out[0], err[0]}) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  result.pid = pid;
  result.stdout_fd = out[0];
  result.stderr_fd = err[0];
  return result;
}

}  // namespace msl::launcher
