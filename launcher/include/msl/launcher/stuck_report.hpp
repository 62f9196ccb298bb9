// What a process that does not stop is doing, taken before the launcher escalates to SIGTERM: every process
// of its group with each thread's name, state and the system call it waits in (/proc), then, when gdb is on
// PATH, each process's stacks. A hang at a tournament (or in one CI run of a hundred) then names its thread
// and its call instead of leaving only "ignored SIGINT for 5.0 s".
#pragma once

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

/// "clock_nanosleep" for an x86-64 system call number seen in /proc (the common blocking ones), else
/// "syscall N".
std::string syscall_name(long number);

/// "3 threads in 1 process: 2 in futex, 1 in epoll_wait"
std::string summarize_threads(const std::vector<ThreadState>& threads);

/// One line per thread: "  pid 12 tid 14 (dds.udp.7412) S in recvfrom".
std::string format_threads(const std::vector<ThreadState>& threads);

/// gdb's "thread apply all bt" of each process in `pids` (at most max_processes), each bounded by
/// timeout_s; a line saying gdb is missing when `gdb` is empty.
std::string process_stacks(const std::vector<int>& pids, const std::string& gdb, double timeout_s,
                           std::size_t max_processes = 4);

/// The path of `name` on $PATH, or "".
std::string find_on_path(const std::string& name);

}  // namespace msl::launcher
