// Runs a deployment for real (POSIX): spawns what the Supervisor says, forwards signals to process groups,
// reaps children, prefixes and logs their output, prints the status table. One thread, one poll() loop.
// DDS-free: health heartbeats come in through post_health() from whoever listens to /diagnostics.
#pragma once

#include <signal.h>
#include <termios.h>

#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "msl/launcher/output.hpp"
#include "msl/launcher/stuck_report.hpp"
#include "msl/launcher/supervisor.hpp"

namespace msl::launcher {

struct RunOptions {
  double duration_s = 0;  ///< stop after this long; 0 = until SIGINT/SIGTERM
  bool colour = false;    ///< ANSI colours in prefixes (a TTY and no NO_COLOR)
};

class Runner {
 public:
  /// Blocks SIGINT, SIGTERM, SIGHUP, SIGCHLD and SIGUSR1 in the calling thread, so every thread created
  /// afterwards (DDS) inherits the mask and the signals reach only this loop. Create it before any DDS
  /// participant.
  Runner(Supervisor& supervisor, RunOptions options);
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  /// Thread-safe: a /diagnostics heartbeat of process `process`.
  void post_health(std::size_t process, int level, std::string message);

  /// Runs until every process ended for good; returns the exit code (0 clean, 1 a failure; 2 cannot even
  /// start).
  int run();

 private:
  struct Stream {
    int fd = -1;
    std::size_t process = 0;
    bool is_stderr = false;
    LineSplitter splitter;
  };
  struct Health {
    std::size_t process;
    int level;
    std::string message;
  };
  struct StuckReport {
    std::size_t process = 0;
    int group = 0;
    int signal = 0;      ///< sent when the report is done
    std::string header;  ///< the threads, taken when it was found stuck
    std::unique_ptr<StackCapture> stacks;
  };

  bool prepare_log_dir();
  void execute(const std::vector<Action>& actions, TimePoint now);
  void reap(TimePoint now);
  void read_stream(Stream& stream);
  void write_line(std::size_t process, bool is_stderr, const std::string& line);
  void print_events();
  void print_table(TimePoint now);
  void write_status_file(TimePoint now);
  void launcher_message(const std::string& text, bool error);
  void kill_leftover_groups();
  /// A process that ignored SIGINT: its threads now (stuck_report.hpp), its stacks from gdb while the loop
  /// goes on; then the report goes to its log and `signal` to its group, and the supervisor's timer starts.
  void start_stuck_report(std::size_t process, int group, int signal, TimePoint now);
  void finish_stuck_report(std::size_t process, TimePoint now);
  void finish_stuck_reports(TimePoint now, bool all);  ///< those whose stacks are in (all: every one)
  void drain_streams(int timeout_ms);

  Supervisor& supervisor_;
  RunOptions options_;
  sigset_t blocked_{};
  sigset_t previous_mask_{};
  int signal_fd_ = -1;
  int wake_[2] = {-1, -1};
  std::mutex health_mutex_;
  std::vector<Health> health_;
  std::vector<Stream> streams_;
  std::map<int, std::size_t> pid_to_process_;
  std::map<int, std::size_t> groups_;  ///< process group id -> process (kept after the leader is reaped)
  std::vector<std::unique_ptr<std::ofstream>> logs_;
  std::ofstream launcher_log_;
  std::size_t name_width_ = 0;
  bool keyboard_ = false;
  termios saved_termios_{};
  std::string pid_file_;
  std::vector<StuckReport> stuck_;
};

}  // namespace msl::launcher
