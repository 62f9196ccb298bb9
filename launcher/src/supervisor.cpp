#include "msl/launcher/supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>

namespace msl::launcher {
namespace {

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

double elapsed_s(TimePoint from, TimePoint to) { return std::chrono::duration<double>(to - from).count(); }

std::string fixed(double v, int digits = 1) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

}  // namespace

const char* to_string(ProcessState state) {
  switch (state) {
    case ProcessState::kWaiting:
      return "waiting";
    case ProcessState::kRunning:
      return "running";
    case ProcessState::kBackoff:
      return "backoff";
    case ProcessState::kStopping:
      return "stopping";
    case ProcessState::kExited:
      return "exited";
    case ProcessState::kFailed:
      return "FAILED";
    case ProcessState::kSkipped:
      return "skipped";
  }
  return "?";
}

bool is_terminal(ProcessState s) {
  return s == ProcessState::kExited || s == ProcessState::kFailed || s == ProcessState::kSkipped;
}

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGKILL:
      return "SIGKILL";
    case SIGSEGV:
      return "SIGSEGV";
    case SIGABRT:
      return "SIGABRT";
    case SIGHUP:
      return "SIGHUP";
    case SIGQUIT:
      return "SIGQUIT";
    case SIGPIPE:
      return "SIGPIPE";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGUSR1:
      return "SIGUSR1";
    default:
      return "signal " + std::to_string(signal);
  }
}

std::string ExitStatus::text() const {
  return signaled ? "killed by " + signal_name(code) : "exit code " + std::to_string(code);
}

double respawn_delay_s(const RespawnSpec& spec, int n) {
  return std::min(spec.delay_s * std::pow(spec.backoff, std::max(0, n - 1)), spec.max_delay_s);
}

Supervisor::Supervisor(Deployment deployment) : deployment_(std::move(deployment)) {
  order_ = start_order(deployment_);
  const std::size_t n = deployment_.processes.size();
  status_.resize(n);
  dependents_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& dep : deployment_.processes[i].depends_on)
      if (auto j = find_process(deployment_, dep.name)) dependents_[*j].push_back(i);
}

void Supervisor::event(Event::Severity severity, std::size_t process, std::string text) {
  events_.push_back(
      {severity, process < status_.size() ? deployment_.processes[process].name : "", std::move(text)});
}

std::vector<Event> Supervisor::take_events() {
  std::vector<Event> out;
  out.swap(events_);
  return out;
}

void Supervisor::fail(std::size_t i, ProcessState state, const std::string& reason) {
  status_[i].state = state;
  status_[i].detail = reason;
  failures_.push_back(deployment_.processes[i].name + ": " + reason);
  event(Event::Severity::kError, i, reason);
}

Supervisor::DependencyState Supervisor::dependency_state(const Dependency& dep) const {
  const auto j = find_process(deployment_, dep.name);
  if (!j) return DependencyState::kNever;
  const ProcessStatus& s = status_[*j];
  switch (dep.condition) {
    case Condition::kStarted:
      if (s.starts > 0) return DependencyState::kSatisfied;
      return is_terminal(s.state) ? DependencyState::kNever : DependencyState::kPending;
    case Condition::kHealthy:
      if (s.state == ProcessState::kRunning && s.healthy) return DependencyState::kSatisfied;
      return is_terminal(s.state) ? DependencyState::kNever : DependencyState::kPending;
    case Condition::kCompleted:
      if (s.state == ProcessState::kExited && s.last_exit && s.last_exit->success())
        return DependencyState::kSatisfied;
      return is_terminal(s.state) ? DependencyState::kNever : DependencyState::kPending;
  }
  return DependencyState::kPending;
}

bool Supervisor::dependents_terminal(std::size_t i) const {
  return std::all_of(dependents_[i].begin(), dependents_[i].end(),
                     [this](std::size_t j) { return is_terminal(status_[j].state); });
}

void Supervisor::start(std::size_t i, std::vector<Action>* actions) {
  // Running with pid 0 until the caller reports on_started: nothing else may start it twice meanwhile.
  status_[i].state = ProcessState::kRunning;
  status_[i].pid = 0;
  status_[i].healthy = false;
  status_[i].was_healthy = false;
  status_[i].health_level = -1;
  status_[i].last_heartbeat.reset();
  status_[i].detail.clear();
  actions->push_back({Action::Kind::kStart, i, 0});
}

void Supervisor::signal(std::size_t i, int sig, TimePoint now, std::vector<Action>* actions) {
  ProcessStatus& s = status_[i];
  const ProcessSpec& spec = deployment_.processes[i];
  s.state = ProcessState::kStopping;
  s.stop_signal = sig;
  s.stop_signal_at = now;
  if (sig == SIGINT) s.sigint_at = now;
  if (sig == SIGTERM) s.sigterm_at = now;
  s.next_signal_at = now + seconds(sig == SIGINT ? spec.stop_timeout_s : spec.kill_timeout_s);
  s.detail = signal_name(sig) + " sent";
  actions->push_back({Action::Kind::kSignal, i, sig});
}

std::vector<Action> Supervisor::step(TimePoint now) {
  std::vector<Action> actions;
  const std::size_t n = status_.size();
  if (!stopping_) {
    for (std::size_t i = 0; i < n; ++i) {
      ProcessStatus& s = status_[i];
      const ProcessSpec& spec = deployment_.processes[i];
      if (s.state == ProcessState::kRunning && s.pid != 0 && spec.health.enabled && !s.was_healthy &&
          now - s.started_at >= seconds(spec.health.timeout_s)) {
        fail(i, ProcessState::kRunning,
             "not healthy within " + fixed(spec.health.timeout_s) + " s (no OK heartbeat from node '" +
                 spec.health.node + "' on /diagnostics" +
                 (s.health_level < 0 ? "" : "; last level " + std::to_string(s.health_level)) + ")");
        request_stop(now, spec.name + " is not healthy");
        break;
      }
      if (s.state == ProcessState::kBackoff && now >= s.next_start_at) start(i, &actions);
    }
  }
  if (!stopping_) {
    for (std::size_t i : order_) {
      ProcessStatus& s = status_[i];
      if (s.state != ProcessState::kWaiting) continue;
      std::string waiting_for;
      std::string never;
      for (const auto& dep : deployment_.processes[i].depends_on) {
        const DependencyState d = dependency_state(dep);
        if (d == DependencyState::kNever && never.empty()) never = dep.name;
        if (d == DependencyState::kPending)
          waiting_for += (waiting_for.empty() ? "" : ", ") + dep.name + " " + to_string(dep.condition);
      }
      if (!never.empty()) {
        fail(i, ProcessState::kSkipped,
             "not started: dependency '" + never + "' ended without meeting its condition");
        if (deployment_.processes[i].required)
          request_stop(now, deployment_.processes[i].name + " cannot start");
      } else if (waiting_for.empty()) {
        start(i, &actions);
      } else {
        s.detail = "waiting for " + waiting_for;
      }
    }
  }
  if (stopping_) {
    for (std::size_t i = 0; i < n; ++i) {
      ProcessStatus& s = status_[i];
      if (s.state == ProcessState::kWaiting) {
        s.state = ProcessState::kSkipped;
        s.detail = "not started (stopping)";
      } else if (s.state == ProcessState::kBackoff) {
        // It had crashed and was about to come back: the crash stands.
        if (s.last_exit && !s.last_exit->success())
          fail(i, ProcessState::kFailed, s.last_exit->text() + "; respawn cancelled by the stop");
        else
          s.state = ProcessState::kExited, s.detail = "respawn cancelled by the stop";
      }
    }
    // Reverse dependency order: a process gets SIGINT once everything that depends on it has exited.
    for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
      const std::size_t i = *it;
      ProcessStatus& s = status_[i];
      if (s.state == ProcessState::kRunning && (ignore_order_ || dependents_terminal(i))) {
        signal(i, SIGINT, now, &actions);
      } else if (s.state == ProcessState::kStopping && now >= s.next_signal_at && s.stop_signal != SIGKILL &&
                 !s.signal_pending) {
        const int next = s.stop_signal == SIGINT ? SIGTERM : SIGKILL;
        const double waited = elapsed_s(s.stop_signal_at, now);
        const bool report = next == SIGTERM && !ignore_order_;  // not when the user hurries
        event(next == SIGKILL ? Event::Severity::kError : Event::Severity::kWarn, i,
              "still running " + fixed(waited) + " s after " + signal_name(s.stop_signal) + ", sending " +
                  signal_name(next) + (report ? " once what it does is recorded" : ""));
        signal(i, next, now, &actions);
        actions.back().report_stuck = report;
        s.signal_pending = report;
      }
    }
  }
  return actions;
}

void Supervisor::on_started(std::size_t i, int pid, TimePoint now) {
  ProcessStatus& s = status_[i];
  s.pid = pid;
  s.started_at = now;
  ++s.starts;
  std::string text = "started, pid " + std::to_string(pid);
  if (s.starts > 1) text += " (respawn " + std::to_string(s.starts - 1) + ")";
  event(Event::Severity::kInfo, i, text);
}

void Supervisor::on_signal_sent(std::size_t i, int sig, TimePoint now) {
  ProcessStatus& s = status_[i];
  if (s.state != ProcessState::kStopping || s.stop_signal != sig || !s.signal_pending) return;
  s.signal_pending = false;
  const ProcessSpec& spec = deployment_.processes[i];
  s.stop_signal_at = now;
  if (sig == SIGTERM) s.sigterm_at = now;
  s.next_signal_at = now + seconds(sig == SIGINT ? spec.stop_timeout_s : spec.kill_timeout_s);
}

void Supervisor::on_start_failed(std::size_t i, const std::string& error, TimePoint now) {
  // An exec failure does not fix itself: no respawn.
  status_[i].pid = 0;
  fail(i, ProcessState::kFailed, "cannot start: " + error);
  ended_for_good(i, now);
}

void Supervisor::ended_for_good(std::size_t i, TimePoint now) {
  const ProcessSpec& spec = deployment_.processes[i];
  if (spec.required && !stopping_) {
    const ProcessStatus& s = status_[i];
    request_stop(now, "required process " + spec.name + " ended (" +
                          (s.last_exit ? s.last_exit->text() : s.detail) + ")");
  }
}

void Supervisor::on_exit(std::size_t i, ExitStatus status, TimePoint now) {
  ProcessStatus& s = status_[i];
  const ProcessSpec& spec = deployment_.processes[i];
  const double ran_s = elapsed_s(s.started_at, now);
  s.pid = 0;
  s.last_exit = status;
  s.healthy = false;

  if (stopping_ || s.state == ProcessState::kStopping) {
    // Clean = gone after SIGINT alone, with exit code 0 or by the SIGINT itself (shell scripts).
    const bool by_sigint = status.signaled && status.code == SIGINT;
    const bool clean = (s.stop_signal == 0 || s.stop_signal == SIGINT) && (status.success() || by_sigint);
    if (clean) {
      s.state = ProcessState::kExited;
      s.detail = s.stop_signal ? "stopped (" + status.text() + ")" : status.text();
      event(Event::Severity::kInfo, i, s.detail);
    } else if (s.stop_signal == SIGTERM || s.stop_signal == SIGKILL) {
      fail(i, ProcessState::kFailed,
           "ignored SIGINT for " + fixed(elapsed_s(s.sigint_at, s.sigterm_at)) + " s" +
               (s.stop_signal == SIGKILL
                    ? " and SIGTERM for " + fixed(elapsed_s(s.sigterm_at, s.stop_signal_at)) + " s"
                    : "") +
               "; " +
               (status.signaled && status.code == s.stop_signal
                    ? "ended by " + signal_name(s.stop_signal)
                    : status.text() + " after " + signal_name(s.stop_signal)));
    } else {
      fail(i, ProcessState::kFailed, status.text() + " while stopping");
    }
    return;
  }

  if (ran_s >= spec.respawn.reset_after_s) s.consecutive_respawns = 0;
  const bool failed = !status.success();
  // Exit code 2 of an msl node is a configuration error: the same configuration fails the same way again.
  if (spec.node_options && !status.signaled && status.code == kConfigurationErrorExit) {
    fail(i, ProcessState::kFailed,
         "configuration error (exit code 2) after " + fixed(ran_s) + " s; not respawned, see its log");
    ended_for_good(i, now);
    return;
  }
  const bool respawn = spec.respawn.policy == RespawnPolicy::kAlways ||
                       (spec.respawn.policy == RespawnPolicy::kOnFailure && failed);
  if (!respawn) {
    if (failed) {
      fail(i, ProcessState::kFailed, status.text() + " after " + fixed(ran_s) + " s");
    } else {
      s.state = ProcessState::kExited;
      s.detail = status.text();
      event(Event::Severity::kInfo, i, "finished (" + status.text() + " after " + fixed(ran_s) + " s)");
    }
    ended_for_good(i, now);
    return;
  }
  if (spec.respawn.max_retries >= 0 && s.consecutive_respawns >= spec.respawn.max_retries) {
    fail(i, ProcessState::kFailed,
         "crash loop: " + status.text() + " after " + fixed(ran_s) + " s, giving up after " +
             std::to_string(s.consecutive_respawns) + " respawn" + (s.consecutive_respawns == 1 ? "" : "s") +
             " (max_retries " + std::to_string(spec.respawn.max_retries) + ")");
    ended_for_good(i, now);
    return;
  }
  ++s.consecutive_respawns;
  const double delay = respawn_delay_s(spec.respawn, s.consecutive_respawns);
  s.state = ProcessState::kBackoff;
  s.next_start_at = now + seconds(delay);
  s.detail = status.text() + "; respawn " + std::to_string(s.consecutive_respawns) +
             (spec.respawn.max_retries >= 0 ? "/" + std::to_string(spec.respawn.max_retries) : "") + " in " +
             fixed(delay, 2) + " s";
  event(failed ? Event::Severity::kWarn : Event::Severity::kInfo, i,
        status.text() + " after " + fixed(ran_s) + " s; respawn " + std::to_string(s.consecutive_respawns) +
            (spec.respawn.max_retries >= 0 ? " of " + std::to_string(spec.respawn.max_retries) : "") +
            " in " + fixed(delay, 2) + " s");
}

void Supervisor::on_health(std::size_t i, int level, const std::string& message, TimePoint now) {
  ProcessStatus& s = status_[i];
  if (s.state != ProcessState::kRunning && s.state != ProcessState::kStopping) return;
  if (s.pid == 0) return;
  s.last_heartbeat = now;
  s.health_level = level;
  const bool ok = level == 0;
  if (ok && !s.healthy) event(Event::Severity::kInfo, i, "healthy (/diagnostics OK: " + message + ")");
  if (!ok && s.healthy)
    event(Event::Severity::kWarn, i,
          "unhealthy (/diagnostics level " + std::to_string(level) + ": " + message + ")");
  s.healthy = ok;
  s.was_healthy = s.was_healthy || ok;
}

void Supervisor::request_stop(TimePoint, const std::string& reason) {
  if (stopping_) return;
  stopping_ = true;
  stop_reason_ = reason;
  event(Event::Severity::kInfo, status_.size(), "stopping: " + reason);
}

void Supervisor::escalate(TimePoint now) {
  if (!stopping_) return request_stop(now, "escalated");
  ignore_order_ = true;
  for (auto& s : status_)
    if (s.state == ProcessState::kStopping) s.next_signal_at = now, s.signal_pending = false;
  event(Event::Severity::kWarn, status_.size(), "stop escalated: signalling every process now");
}

bool Supervisor::finished() const {
  return std::all_of(status_.begin(), status_.end(),
                     [](const ProcessStatus& s) { return is_terminal(s.state); });
}

bool Supervisor::start_phase_done() const {
  return std::none_of(status_.begin(), status_.end(),
                      [](const ProcessStatus& s) { return s.state == ProcessState::kWaiting; });
}

std::optional<TimePoint> Supervisor::next_deadline() const {
  std::optional<TimePoint> next;
  auto consider = [&next](TimePoint t) {
    if (!next || t < *next) next = t;
  };
  for (std::size_t i = 0; i < status_.size(); ++i) {
    const ProcessStatus& s = status_[i];
    const ProcessSpec& spec = deployment_.processes[i];
    if (s.state == ProcessState::kBackoff) consider(s.next_start_at);
    if (s.state == ProcessState::kStopping && s.stop_signal != SIGKILL && !s.signal_pending)
      consider(s.next_signal_at);
    if (s.state == ProcessState::kRunning && s.pid != 0 && spec.health.enabled && !s.was_healthy)
      consider(s.started_at + seconds(spec.health.timeout_s));
  }
  return next;
}

}  // namespace msl::launcher
