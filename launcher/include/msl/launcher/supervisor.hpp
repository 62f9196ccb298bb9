// The launcher's state machine: which process to start, respawn or signal, and when. DDS-free and free of
// system calls: it is fed events (started, exited, heartbeat, stop request) with the time they happened, and
// returns actions for the caller to carry out. Tests drive it with a hand-made clock.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "msl/launcher/deployment.hpp"

namespace msl::launcher {

using Clock = std::chrono::steady_clock;
using TimePoint = Clock::time_point;

enum class ProcessState {
  kWaiting,   ///< not started yet: waiting for its dependencies
  kRunning,   ///< started and not yet asked to stop
  kBackoff,   ///< exited; a respawn is scheduled
  kStopping,  ///< a stop signal was sent
  kExited,    ///< ended for good, cleanly
  kFailed,    ///< ended for good, a failure (named in failures())
  kSkipped,   ///< never started (a dependency failed, or the deployment stopped first)
};

const char* to_string(ProcessState state);
bool is_terminal(ProcessState state);

/// How a process ended (waitpid status, decoded).
/// Exit code of an msl node whose configuration is wrong (msl::runtime::kConfigurationErrorExit): never
/// respawned.
inline constexpr int kConfigurationErrorExit = 2;

struct ExitStatus {
  bool signaled = false;  ///< killed by a signal
  int code = 0;           ///< exit code, or the signal number when signaled
  static ExitStatus exited(int code) { return {false, code}; }
  static ExitStatus killed(int signal) { return {true, signal}; }
  bool success() const { return !signaled && code == 0; }
  std::string text() const;  ///< "exit code 1", "killed by SIGKILL"
};

/// Something the caller must do now.
struct Action {
  enum class Kind { kStart, kSignal };
  Kind kind = Kind::kStart;
  std::size_t process = 0;
  int signal = 0;  ///< for kSignal: SIGINT, SIGTERM or SIGKILL, to the process group
  /// kSignal: the process ignored SIGINT for its whole stop_timeout_s; record what it does before SIGTERM.
  bool report_stuck = false;
};

/// Something worth telling the user.
struct Event {
  enum class Severity { kInfo, kWarn, kError };
  Severity severity = Severity::kInfo;
  std::string process;  ///< "" = the deployment as a whole
  std::string text;
};

/// Everything known about one process, for decisions and the status table.
struct ProcessStatus {
  ProcessState state = ProcessState::kWaiting;
  int pid = 0;
  int starts = 0;                ///< successful starts so far
  int consecutive_respawns = 0;  ///< respawns since the last run that lasted reset_after_s
  TimePoint started_at{};
  TimePoint next_start_at{};    ///< kBackoff: when the respawn happens
  int stop_signal = 0;          ///< last stop signal sent (0 = none)
  TimePoint stop_signal_at{};   ///< when it was sent
  TimePoint sigint_at{};        ///< when this stop began
  TimePoint sigterm_at{};       ///< when SIGTERM was sent (if it was)
  TimePoint next_signal_at{};   ///< kStopping: when to escalate
  bool signal_pending = false;  ///< the runner records what it does first: no escalation until on_signal_sent
  std::optional<ExitStatus> last_exit;
  bool healthy = false;      ///< this run's last heartbeat said OK
  bool was_healthy = false;  ///< this run has said OK at least once
  std::optional<TimePoint> last_heartbeat;
  int health_level = -1;  ///< last DiagnosticStatus.level, -1 = none yet
  std::string detail;     ///< why it waits / failed, for the table
};

class Supervisor {
 public:
  explicit Supervisor(Deployment deployment);

  /// Decides what to do at `now`: starts (in dependency order), respawns, stop signals and escalations.
  /// Call after every event and at next_deadline(). For each kStart, report on_started or on_start_failed.
  std::vector<Action> step(TimePoint now);

  void on_started(std::size_t process, int pid, TimePoint now);
  /// The signal of a kSignal action with report_stuck went out only now (the caller first recorded what the
  /// process was doing): its escalation timer starts here, not before.
  void on_signal_sent(std::size_t process, int signal, TimePoint now);
  void on_start_failed(std::size_t process, const std::string& error, TimePoint now);
  void on_exit(std::size_t process, ExitStatus status, TimePoint now);
  /// A /diagnostics heartbeat of the process (DiagnosticStatus.level: 0 OK, 1 WARN, 2 ERROR, 3 STALE).
  void on_health(std::size_t process, int level, const std::string& message, TimePoint now);

  /// Orderly stop: SIGINT to each process once its dependents have exited, SIGTERM after stop_timeout_s,
  /// SIGKILL after a further kill_timeout_s. A second call is ignored; see escalate().
  void request_stop(TimePoint now, const std::string& reason);
  /// The user insists (second Ctrl-C): stop everything now regardless of order and skip to the next signal.
  void escalate(TimePoint now);

  bool stopping() const { return stopping_; }
  /// Every process ended for good (or never started).
  bool finished() const;
  /// No process is waiting for its dependencies any more (the start phase is over).
  bool start_phase_done() const;
  /// The earliest time step() has something to do without a new event (respawn, escalation, health timeout).
  std::optional<TimePoint> next_deadline() const;

  std::vector<Event> take_events();
  /// 0 when everything ran and stopped cleanly, 1 otherwise (see failures()).
  int exit_code() const { return failures_.empty() ? 0 : 1; }
  /// One line per failure, each naming the process.
  const std::vector<std::string>& failures() const { return failures_; }
  const std::vector<ProcessStatus>& status() const { return status_; }
  const Deployment& deployment() const { return deployment_; }
  const std::vector<std::size_t>& order() const { return order_; }
  const std::string& stop_reason() const { return stop_reason_; }

 private:
  enum class DependencyState { kPending, kSatisfied, kNever };
  DependencyState dependency_state(const Dependency& dep) const;
  bool dependents_terminal(std::size_t process) const;
  void fail(std::size_t process, ProcessState state, const std::string& reason);
  void event(Event::Severity severity, std::size_t process, std::string text);
  void ended_for_good(std::size_t process, TimePoint now);
  void start(std::size_t process, std::vector<Action>* actions);
  void signal(std::size_t process, int sig, TimePoint now, std::vector<Action>* actions);

  Deployment deployment_;
  std::vector<std::size_t> order_;
  std::vector<std::vector<std::size_t>> dependents_;
  std::vector<ProcessStatus> status_;
  std::vector<Event> events_;
  std::vector<std::string> failures_;
  bool stopping_ = false;
  bool ignore_order_ = false;
  std::string stop_reason_;
};

/// Respawn delay before the n-th consecutive respawn (n >= 1): min(delay_s * backoff^(n-1), max_delay_s).
double respawn_delay_s(const RespawnSpec& spec, int n);

/// "SIGINT", "SIGKILL", ... or "signal N".
std::string signal_name(int signal);

}  // namespace msl::launcher
