#include "msl/launcher/stuck_report.hpp"

#include <signal.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>

#include "msl/launcher/deployment.hpp"
#include "msl/launcher/spawn.hpp"

namespace msl::launcher {
namespace fs = std::filesystem;

namespace {

std::string read_first_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

// /proc/PID/stat is "pid (comm) state ppid pgrp ..."; comm may hold spaces and parentheses.
struct Stat {
  std::string comm;
  char state = '?';
  int group = -1;
};

bool parse_stat(const std::string& line, Stat* out) {
  const auto open = line.find('(');
  const auto close = line.rfind(')');
  if (open == std::string::npos || close == std::string::npos || close < open) return false;
  out->comm = line.substr(open + 1, close - open - 1);
  std::istringstream rest(line.substr(close + 1));
  int ppid = 0;
  return static_cast<bool>(rest >> out->state >> ppid >> out->group);
}

// /proc/PID/task/TID/syscall: "NR args... sp pc" while in a system call, "-1 sp pc" when blocked outside
// one, "running" when on a CPU.
std::string syscall_of(const fs::path& file) {
  const std::string line = read_first_line(file);
  if (line.empty()) return "";
  std::istringstream in(line);
  std::string first;
  in >> first;
  if (first == "running") return "running";
  char* end = nullptr;
  const long nr = std::strtol(first.c_str(), &end, 10);
  if (end == first.c_str()) return "";
  return nr < 0 ? "no system call" : syscall_name(nr);
}

std::string where(const std::string& call) { return call == "running" ? call : "in " + call; }

}  // namespace

std::string syscall_name(long number) {
  // The calls a stuck thread waits in; <sys/syscall.h> gives this architecture's numbers.
  static const std::pair<long, const char*> kNames[] = {
      {SYS_read, "read"},
      {SYS_write, "write"},
      {SYS_close, "close"},
#ifdef SYS_poll
      {SYS_poll, "poll"},
#endif
      {SYS_ppoll, "ppoll"},
#ifdef SYS_select
      {SYS_select, "select"},
#endif
      {SYS_pselect6, "pselect6"},
#ifdef SYS_epoll_wait
      {SYS_epoll_wait, "epoll_wait"},
#endif
      {SYS_epoll_pwait, "epoll_pwait"},
      {SYS_ioctl, "ioctl"},
#ifdef SYS_pause
      {SYS_pause, "pause"},
#endif
      {SYS_nanosleep, "nanosleep"},
      {SYS_clock_nanosleep, "clock_nanosleep"},
      {SYS_connect, "connect"},
      {SYS_accept, "accept"},
      {SYS_accept4, "accept4"},
      {SYS_sendto, "sendto"},
      {SYS_recvfrom, "recvfrom"},
      {SYS_sendmsg, "sendmsg"},
      {SYS_recvmsg, "recvmsg"},
      {SYS_recvmmsg, "recvmmsg"},
      {SYS_sendmmsg, "sendmmsg"},
      {SYS_wait4, "wait4"},
      {SYS_waitid, "waitid"},
      {SYS_fcntl, "fcntl"},
      {SYS_flock, "flock"},
      {SYS_futex, "futex"},
      {SYS_rt_sigtimedwait, "rt_sigtimedwait"},
      {SYS_rt_sigsuspend, "rt_sigsuspend"},
      {SYS_restart_syscall, "restart_syscall"},
      {SYS_openat, "openat"},
      {SYS_exit_group, "exit_group"},
  };
  for (const auto& [nr, name] : kNames)
    if (nr == number) return name;
  return "syscall " + std::to_string(number);
}

std::vector<ThreadState> group_threads(int group, const std::string& proc_root) {
  std::vector<ThreadState> out;
  std::error_code ec;
  for (const auto& process : fs::directory_iterator(proc_root, ec)) {
    const std::string pid_text = process.path().filename().string();
    if (!all_digits(pid_text)) continue;
    Stat stat;
    if (!parse_stat(read_first_line(process.path() / "stat"), &stat) || stat.group != group) continue;
    const int pid = std::stoi(pid_text);
    std::error_code task_ec;
    bool any = false;
    for (const auto& task : fs::directory_iterator(process.path() / "task", task_ec)) {
      const std::string tid_text = task.path().filename().string();
      if (!all_digits(tid_text)) continue;
      Stat thread;
      if (!parse_stat(read_first_line(task.path() / "stat"), &thread)) continue;  // gone meanwhile
      out.push_back(
          {pid, std::stoi(tid_text), thread.comm, thread.state, syscall_of(task.path() / "syscall")});
      any = true;
    }
    if (!any) out.push_back({pid, pid, stat.comm, stat.state, syscall_of(process.path() / "syscall")});
  }
  std::sort(out.begin(), out.end(), [](const ThreadState& a, const ThreadState& b) {
    return std::tie(a.pid, a.tid) < std::tie(b.pid, b.tid);
  });
  return out;
}

std::vector<int> thread_pids(const std::vector<ThreadState>& threads) {
  std::vector<int> pids;
  for (const auto& t : threads)
    if (std::find(pids.begin(), pids.end(), t.pid) == pids.end()) pids.push_back(t.pid);
  return pids;
}

std::string summarize_threads(const std::vector<ThreadState>& threads) {
  std::map<std::string, int> by_call;
  for (const auto& t : threads) ++by_call[t.syscall.empty() ? "unknown" : t.syscall];
  const std::vector<int> pids = thread_pids(threads);
  std::vector<std::pair<std::string, int>> sorted(by_call.begin(), by_call.end());
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string text = std::to_string(threads.size()) + (threads.size() == 1 ? " thread" : " threads") +
                     " in " + std::to_string(pids.size()) + (pids.size() == 1 ? " process" : " processes");
  for (std::size_t i = 0; i < sorted.size(); ++i)
    text += (i == 0 ? ": " : ", ") + std::to_string(sorted[i].second) + " " + where(sorted[i].first);
  return text;
}

std::string format_threads(const std::vector<ThreadState>& threads) {
  std::string text;
  for (const auto& t : threads)
    text += "  pid " + std::to_string(t.pid) + " tid " + std::to_string(t.tid) + " (" + t.name + ") " +
            std::string(1, t.state) + (t.syscall.empty() ? "" : " " + where(t.syscall)) + "\n";
  return text;
}

StackCapture::StackCapture(const std::vector<int>& pids, const std::string& gdb, double timeout_s,
                           Clock::time_point now, std::size_t max_processes)
    : deadline_(now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s))) {
  if (gdb.empty()) {
    missing_ = "  (no stacks: gdb is not installed)\n";
    return;
  }
  for (std::size_t i = 0; i < pids.size() && i < max_processes; ++i) {
    Run r;
    r.pid = pids[i];
    const Spawned s = spawn_process({{gdb, "-p", std::to_string(pids[i]), "-batch", "-nx", "-ex",
                                      "set pagination off", "-ex", "thread apply all bt 40"},
                                     {},
                                     ""});
    if (s.pid < 0) {
      r.output = "cannot start gdb: " + s.error + "\n";
    } else {
      r.gdb_pid = s.pid;
      r.fds[0] = s.stdout_fd;
      r.fds[1] = s.stderr_fd;
    }
    runs_.push_back(std::move(r));
  }
  if (pids.size() > max_processes)
    missing_ = "  (" + std::to_string(pids.size() - max_processes) + " more processes without stacks)\n";
}

StackCapture::~StackCapture() {
  if (!finished_) finish();
}

std::vector<int> StackCapture::fds() const {
  std::vector<int> out;
  for (const Run& r : runs_)
    for (int fd : r.fds)
      if (fd >= 0) out.push_back(fd);
  return out;
}

void StackCapture::read() {
  char buffer[4096];
  for (Run& r : runs_) {
    for (int& fd : r.fds) {
      while (fd >= 0) {
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n > 0) {
          r.output.append(buffer, static_cast<std::size_t>(n));
        } else if (n < 0 && errno == EINTR) {
          continue;
        } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
          break;
        } else {
          ::close(fd);  // end of file: gdb is done
          fd = -1;
        }
      }
    }
  }
}

bool StackCapture::done(Clock::time_point now) const { return fds().empty() || now >= deadline_; }

std::string StackCapture::finish() {
  finished_ = true;
  read();
  std::string text;
  for (Run& r : runs_) {
    bool timed_out = false;
    if (r.gdb_pid > 0) {
      timed_out = r.fds[0] >= 0 || r.fds[1] >= 0;
      if (timed_out) ::kill(-r.gdb_pid, SIGKILL);
      ::waitpid(r.gdb_pid, nullptr, 0);       // the launcher may have reaped it already: ECHILD, fine
      if (timed_out) ::kill(r.pid, SIGCONT);  // a tracer killed mid-attach can leave its tracee stopped
      for (int& fd : r.fds)
        if (fd >= 0) ::close(fd), fd = -1;
    }
    text += "  stacks of pid " + std::to_string(r.pid) + " (gdb):\n";
    // gdb's own chatter (symbol loading, attach and detach) is left out; its errors are kept if nothing else
    // came.
    std::istringstream in(r.output);
    std::string line, kept, all;
    while (std::getline(in, line)) {
      all += "    " + line + "\n";
      if (line.rfind("Thread ", 0) == 0 || line.rfind("#", 0) == 0) kept += "    " + line + "\n";
    }
    text += kept.empty() ? all : kept;
    if (timed_out) text += "    (gdb did not finish in time)\n";
  }
  return text + missing_;
}

std::string find_on_path(const std::string& name) {
  ExecutableSearch search;
  search.getenv = [](const std::string& key) -> std::optional<std::string> {
    const char* value = std::getenv(key.c_str());
    return value ? std::optional<std::string>(value) : std::nullopt;
  };
  return search.find(name).value_or("");
}

}  // namespace msl::launcher
