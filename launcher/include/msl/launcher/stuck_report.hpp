// What a process that does not stop is doing, taken before the launcher escalates to SIGTERM: every process
// of its group with each thread's name, state and the system call it waits in (/proc), then, when gdb is on
// PATH, each process's stacks. A hang at a tournament (or in one CI run of a hundred) then names its thread
// and its call instead of leaving only "ignored SIGINT for 5.0 s".
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace msl::launcher {

struct ThreadState {
  int pid = 0;
  int tid = 0;
  std::string name;     ///< the thread's comm
  char state = '?';     ///< R running, S sleeping, D disk wait, T stopped, Z zombie, ...
  std::string syscall;  ///< "futex", "syscall 425", "running" (user space), "" = unreadable
};

/// Threads of every process whose process group is `group`, by pid then tid. proc_root: for tests.
std::vector<ThreadState> group_threads(int group, const std::string& proc_root = "/proc");

/// The distinct processes of `threads`, in their order.
std::vector<int> thread_pids(const std::vector<ThreadState>& threads);

/// "clock_nanosleep" for a system call number of this architecture seen in /proc (the common blocking ones),
/// else "syscall N".
std::string syscall_name(long number);

/// "3 threads in 1 process: 2 in futex, 1 in epoll_wait"
std::string summarize_threads(const std::vector<ThreadState>& threads);

/// One line per thread: "  pid 12 tid 14 (dds.udp.7412) S in recvfrom".
std::string format_threads(const std::vector<ThreadState>& threads);

/// gdb's "thread apply all bt" of some processes, taken without blocking the caller: poll fds() and call
/// read() when they are ready; done() once every gdb ended or the deadline passed; finish() ends the rest
/// and gives the stacks. With `gdb` empty it is done at once and says gdb is missing.
class StackCapture {
 public:
  using Clock = std::chrono::steady_clock;
  StackCapture(const std::vector<int>& pids, const std::string& gdb, double timeout_s, Clock::time_point now,
               std::size_t max_processes = 4);
  ~StackCapture();
  StackCapture(const StackCapture&) = delete;
  StackCapture& operator=(const StackCapture&) = delete;

  std::vector<int> fds() const;
  void read();
  bool done(Clock::time_point now) const;
  Clock::time_point deadline() const { return deadline_; }
  /// Kills the gdbs still running, reaps them, and returns each process's stacks, indented.
  std::string finish();

 private:
  struct Run {
    int pid = 0;  // the traced process
    int gdb_pid = -1;
    int fds[2] = {-1, -1};
    std::string output;
  };
  std::vector<Run> runs_;
  std::string missing_;
  Clock::time_point deadline_;
  bool finished_ = false;
};

/// The path of executable `name` on $PATH (ExecutableSearch), or "".
std::string find_on_path(const std::string& name);

}  // namespace msl::launcher
