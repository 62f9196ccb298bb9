#include "msl/launcher/runner.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <thread>

#include "msl/launcher/command.hpp"
#include "msl/launcher/param_check.hpp"
#include "msl/launcher/shm_cleanup.hpp"
#include "msl/launcher/spawn.hpp"
#include "msl/launcher/status_table.hpp"
#include "msl/launcher/stuck_report.hpp"

namespace msl::launcher {
namespace fs = std::filesystem;

namespace {

constexpr const char* kSelf = "msl-launch";

void write_all(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // stdout closed: keep supervising anyway
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

ExitStatus decode(int status) {
  if (WIFSIGNALED(status)) return ExitStatus::killed(WTERMSIG(status));
  return ExitStatus::exited(WIFEXITED(status) ? WEXITSTATUS(status) : 0);
}

std::string wall_time() {
  const std::time_t t = std::time(nullptr);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M:%S", std::localtime(&t));
  return buffer;
}

std::string fixed(double v, int digits = 1) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

bool process_alive(int pid) { return pid > 0 && (::kill(pid, 0) == 0 || errno == EPERM); }

}  // namespace

Runner::Runner(Supervisor& supervisor, RunOptions options) : supervisor_(supervisor), options_(options) {
  sigemptyset(&blocked_);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGCHLD, SIGUSR1}) sigaddset(&blocked_, sig);
  pthread_sigmask(SIG_BLOCK, &blocked_, &previous_mask_);
  signal_fd_ = ::signalfd(-1, &blocked_, SFD_CLOEXEC | SFD_NONBLOCK);
  // A closed stdout (`msl-launch | head`) must not kill the launcher while children still run.
  ::signal(SIGPIPE, SIG_IGN);
  if (pipe2(wake_, O_CLOEXEC | O_NONBLOCK) != 0) wake_[0] = wake_[1] = -1;
  // Orphaned grandchildren are reparented to us, so they can be reaped and none outlives the deployment
  // unseen.
  ::prctl(PR_SET_CHILD_SUBREAPER, 1);
  name_width_ = std::strlen(kSelf);
  for (const auto& p : supervisor_.deployment().processes) name_width_ = std::max(name_width_, p.name.size());
  // A keypress prints the table: non-canonical input without echo, but ISIG stays so Ctrl-C is still SIGINT.
  // Only in the foreground (a background process touching the terminal would be stopped with SIGTTOU).
  if (::isatty(0) && ::tcgetpgrp(0) == ::getpgrp() && ::tcgetattr(0, &saved_termios_) == 0) {
    termios raw = saved_termios_;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
    raw.c_cc[VMIN] = 1;
    raw.c_cc[VTIME] = 0;
    keyboard_ = ::tcsetattr(0, TCSANOW, &raw) == 0;
  }
}

Runner::~Runner() {
  if (keyboard_) ::tcsetattr(0, TCSANOW, &saved_termios_);
  for (auto& s : streams_)
    if (s.fd >= 0) ::close(s.fd);
  for (int fd : {signal_fd_, wake_[0], wake_[1]})
    if (fd >= 0) ::close(fd);
  pthread_sigmask(SIG_SETMASK, &previous_mask_, nullptr);
}

void Runner::post_health(std::size_t process, int level, std::string message) {
  {
    std::lock_guard<std::mutex> lock(health_mutex_);
    health_.push_back({process, level, std::move(message)});
  }
  const char byte = 1;
  [[maybe_unused]] const auto n = ::write(wake_[1], &byte, 1);
}

void Runner::launcher_message(const std::string& text, bool error) {
  const std::string prefix = line_prefix(kSelf, name_width_, 0, false);
  const bool red = error && options_.colour;
  write_all(2, (red ? "\033[1;31m" : "") + prefix + text + (red ? "\033[0m" : "") + "\n");
  if (launcher_log_) launcher_log_ << wall_time() << " " << text << "\n" << std::flush;
}

bool Runner::prepare_log_dir() {
  const Deployment& d = supervisor_.deployment();
  std::error_code ec;
  fs::create_directories(d.log_dir, ec);
  if (ec) {
    launcher_message("cannot create log_dir " + d.log_dir + ": " + ec.message(), true);
    return false;
  }
  pid_file_ = (fs::path(d.log_dir) / "msl-launch.pid").string();
  if (std::ifstream in(pid_file_); in) {
    int pid = 0;
    in >> pid;
    if (pid != ::getpid() && process_alive(pid)) {
      launcher_message("deployment '" + d.name + "' already runs as pid " + std::to_string(pid) +
                           " with log_dir " + d.log_dir + " (stop it, or --set log_dir=ANOTHER_DIR)",
                       true);
      pid_file_.clear();
      return false;
    }
  }
  std::ofstream(pid_file_) << ::getpid() << "\n";
  launcher_log_.open(fs::path(d.log_dir) / "msl-launch.log", std::ios::trunc);
  for (const auto& p : d.processes)
    logs_.push_back(
        std::make_unique<std::ofstream>(fs::path(d.log_dir) / (p.name + ".log"), std::ios::trunc));
  return true;
}

void Runner::write_line(std::size_t process, bool is_stderr, const std::string& line) {
  const std::string& name = supervisor_.deployment().processes[process].name;
  write_all(is_stderr ? 2 : 1, line_prefix(name, name_width_, process, options_.colour) + line + "\n");
  *logs_[process] << line << "\n";
}

void Runner::read_stream(Stream& stream) {
  char buffer[65536];
  while (true) {
    const ssize_t n = ::read(stream.fd, buffer, sizeof buffer);
    if (n > 0) {
      for (const auto& line : stream.splitter.feed(buffer, static_cast<std::size_t>(n)))
        write_line(stream.process, stream.is_stderr, line);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    for (const auto& line : stream.splitter.finish()) write_line(stream.process, stream.is_stderr, line);
    ::close(stream.fd);  // end of file (every writer gone) or an error
    stream.fd = -1;
    break;
  }
  logs_[stream.process]->flush();
}

void Runner::execute(const std::vector<Action>& actions, TimePoint now) {
  const Deployment& d = supervisor_.deployment();
  for (const Action& a : actions) {
    print_events();  // what led to this action comes before it
    const ProcessSpec& spec = d.processes[a.process];
    if (a.kind == Action::Kind::kStart) {
      if (checked_after_setup(spec) && supervisor_.status()[a.process].starts == 0) {
        const auto errors =
            check_process(d, spec, [](const std::vector<Command>& c) { return run_commands(c, 20.0); });
        if (!errors.empty()) {
          std::string text;
          for (const auto& e : errors) {
            launcher_message(e.text(), true);
            text += (text.empty() ? "" : "; ") + e.text();
          }
          *logs_[a.process] << "----- msl-launch: configuration error: " << text << "\n" << std::flush;
          supervisor_.on_start_failed(a.process, "configuration error: " + text, now);
          continue;
        }
      }
      Command command = build_command(d, spec);
      // A respawn joins a running system: its nodes expect their streams at once (node.stream_timeout_s).
      if (const int starts = supervisor_.status()[a.process].starts; starts > 0)
        command.env["MSL_RESPAWN"] = std::to_string(starts);
      *logs_[a.process] << "----- " << wall_time() << " msl-launch: starting " << shell_quote(command.argv)
                        << "\n";
      Spawned s = spawn_process(command);
      if (s.pid < 0) {
        *logs_[a.process] << "----- msl-launch: cannot start: " << s.error << "\n" << std::flush;
        supervisor_.on_start_failed(a.process, s.error, now);
        continue;
      }
      *logs_[a.process] << "----- msl-launch: pid " << s.pid << "\n" << std::flush;
      pid_to_process_[s.pid] = a.process;
      groups_[s.pid] = a.process;
      Stream out;
      out.fd = s.stdout_fd;
      out.process = a.process;
      Stream err;
      err.fd = s.stderr_fd;
      err.process = a.process;
      err.is_stderr = true;
      streams_.push_back(std::move(out));
      streams_.push_back(std::move(err));
      supervisor_.on_started(a.process, s.pid, now);
    } else {
      const int pid = supervisor_.status()[a.process].pid;
      if (pid <= 0) continue;
      if (a.signal == SIGINT)
        launcher_message(spec.name + ": sending SIGINT to process group " + std::to_string(pid), false);
      finish_stuck_report(a.process, now);  // a further signal: what its stacks have so far
      if (a.report_stuck) {
        start_stuck_report(a.process, pid, a.signal, now);
        continue;
      }
      // The whole group: a shell script's children get it too.
      if (::kill(-pid, a.signal) != 0) ::kill(pid, a.signal);
    }
  }
}

void Runner::start_stuck_report(std::size_t process, int group, int signal, TimePoint now) {
  const std::string& name = supervisor_.deployment().processes[process].name;
  const std::vector<ThreadState> threads = group_threads(group);
  const std::string gdb = find_on_path("gdb");
  StuckReport r;
  r.process = process;
  r.group = group;
  r.signal = signal;
  r.header = "----- " + wall_time() + " msl-launch: " + name + " did not stop on SIGINT; " +
             summarize_threads(threads) + ":\n" + format_threads(threads);
  // gdb stops each process for a moment, at most 10 s; the other processes' stops go on meanwhile.
  r.stacks = std::make_unique<StackCapture>(thread_pids(threads), gdb, 10.0, now);
  launcher_message(name + ": did not stop on SIGINT; " + summarize_threads(threads) +
                       (gdb.empty() ? " (threads in " : " (threads and stacks in ") +
                       (fs::path(supervisor_.deployment().log_dir) / (name + ".log")).string() + ")",
                   false);
  stuck_.push_back(std::move(r));
  finish_stuck_reports(now, false);  // without gdb it is done now
}

void Runner::finish_stuck_report(std::size_t process, TimePoint now) {
  const auto it = std::find_if(stuck_.begin(), stuck_.end(),
                               [process](const StuckReport& r) { return r.process == process; });
  if (it == stuck_.end()) return;
  StuckReport r = std::move(*it);
  stuck_.erase(it);
  *logs_[r.process] << r.header << r.stacks->finish() << std::flush;
  if (supervisor_.status()[r.process].pid > 0) {
    if (::kill(-r.group, r.signal) != 0) ::kill(r.group, r.signal);
    supervisor_.on_signal_sent(r.process, r.signal, now);
  }
}

void Runner::finish_stuck_reports(TimePoint now, bool all) {
  std::vector<std::size_t> ready;
  for (const StuckReport& r : stuck_)
    if (all || r.stacks->done(now)) ready.push_back(r.process);
  for (std::size_t p : ready) finish_stuck_report(p, now);
}

void Runner::reap(TimePoint now) {
  int status = 0;
  pid_t pid;
  while ((pid = ::waitpid(-1, &status, WNOHANG)) > 0) {
    auto it = pid_to_process_.find(pid);
    if (it == pid_to_process_.end()) continue;  // an orphaned grandchild (we are its subreaper)
    const ExitStatus exit = decode(status);
    *logs_[it->second] << "----- " << wall_time() << " msl-launch: pid " << pid << " ended: " << exit.text()
                       << "\n"
                       << std::flush;
    const std::size_t process = it->second;
    pid_to_process_.erase(it);
    supervisor_.on_exit(process, exit, now);
    finish_stuck_report(process, now);  // ended meanwhile: its report is what gdb got
    if (exit.signaled) {
      // A node killed by a signal cannot remove its shared-memory segments; nobody else would.
      const ShmCleanup c = clean_zombie_shm();
      if (c.segments_removed > 0)
        launcher_message(supervisor_.deployment().processes[process].name + ": removed " +
                             std::to_string(c.segments_removed) + " shared-memory segment" +
                             (c.segments_removed == 1 ? "" : "s") + " it left in /dev/shm",
                         false);
    }
  }
}

void Runner::print_events() {
  for (const Event& e : supervisor_.take_events()) {
    const char* level = e.severity == Event::Severity::kError  ? "ERROR: "
                        : e.severity == Event::Severity::kWarn ? "WARN: "
                                                               : "";
    launcher_message(level + (e.process.empty() ? "" : e.process + ": ") + e.text,
                     e.severity == Event::Severity::kError);
  }
}

void Runner::print_table(TimePoint now) {
  const std::string table = "status of '" + supervisor_.deployment().name + "'" +
                            (supervisor_.finished()   ? " (ended)"
                             : supervisor_.stopping() ? " (stopping)"
                                                      : "") +
                            ":\n" + format_status_table(supervisor_, now);
  write_all(1, table);
  if (launcher_log_) launcher_log_ << table << std::flush;
}

void Runner::write_status_file(TimePoint now) {
  const Deployment& d = supervisor_.deployment();
  const fs::path file = fs::path(d.log_dir) / "status.txt";
  const fs::path tmp = fs::path(d.log_dir) / "status.txt.tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << "deployment '" << d.name << "' (" << d.source << "), msl-launch pid " << ::getpid() << ", updated "
        << wall_time() << (supervisor_.stopping() ? ", stopping: " + supervisor_.stop_reason() : "") << "\n"
        << format_status_table(supervisor_, now);
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);  // atomic: `--status` never reads half a table
}

void Runner::drain_streams(int timeout_ms) {
  const TimePoint until = Clock::now() + std::chrono::milliseconds(timeout_ms);
  while (Clock::now() < until) {
    std::vector<pollfd> fds;
    for (const auto& s : streams_)
      if (s.fd >= 0) fds.push_back({s.fd, POLLIN, 0});
    if (fds.empty()) return;
    if (::poll(fds.data(), fds.size(), 20) <= 0) continue;
    for (auto& s : streams_)
      if (s.fd >= 0) read_stream(s);
  }
}

void Runner::kill_leftover_groups() {
  bool any = false;
  for (const auto& [group, process] : groups_) {
    if (::kill(-group, 0) != 0) continue;
    any = true;
    launcher_message("WARN: " + supervisor_.deployment().processes[process].name +
                         ": processes of its group " + std::to_string(group) +
                         " outlived it; sending SIGKILL",
                     false);
    ::kill(-group, SIGKILL);
  }
  if (!any) return;
  // They are our children now (subreaper): reap them so none is left, not even as a zombie.
  const TimePoint until = Clock::now() + std::chrono::seconds(2);
  while (Clock::now() < until) {
    while (::waitpid(-1, nullptr, WNOHANG) > 0) {
    }
    const bool left =
        std::any_of(groups_.begin(), groups_.end(), [](const auto& g) { return ::kill(-g.first, 0) == 0; });
    if (!left) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

int Runner::run() {
  if (signal_fd_ < 0 || wake_[0] < 0) {
    launcher_message(std::string("cannot set up signal handling: ") + std::strerror(errno), true);
    return 2;
  }
  if (!prepare_log_dir()) return 2;
  const Deployment& d = supervisor_.deployment();
  const TimePoint begin = Clock::now();
  std::optional<TimePoint> end_at;
  if (options_.duration_s > 0)
    end_at = begin +
             std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.duration_s));
  launcher_message("deployment '" + d.name + "': " + std::to_string(d.processes.size()) +
                       " processes, domain_id " + std::to_string(d.domain_id) + ", namespace " +
                       (d.ns.empty() ? "(none)" : d.ns) + ", logs in " + d.log_dir +
                       "; status table: " + (keyboard_ ? "press 's', or " : "") + "kill -USR1 " +
                       std::to_string(::getpid()) + (keyboard_ ? "; 'q' stops" : ""),
                   false);

  bool table_printed = false;
  TimePoint last_status_write{};
  while (true) {
    TimePoint now = Clock::now();
    if (end_at && now >= *end_at && !supervisor_.stopping())
      supervisor_.request_stop(now, "--duration " + fixed(options_.duration_s) + " s elapsed");
    for (int round = 0; round < 1000; ++round) {  // a start can satisfy the next process's `started` at once
      const auto actions = supervisor_.step(now);
      if (actions.empty()) break;
      execute(actions, now);
    }
    print_events();
    if (!table_printed && supervisor_.start_phase_done()) {
      print_table(now);
      table_printed = true;
    }
    if (now - last_status_write >= std::chrono::milliseconds(500)) {
      write_status_file(now);
      last_status_write = now;
    }
    if (supervisor_.finished()) break;

    TimePoint wake_at = now + std::chrono::milliseconds(500);
    if (auto next = supervisor_.next_deadline()) wake_at = std::min(wake_at, *next);
    for (const StuckReport& r : stuck_) wake_at = std::min(wake_at, r.stacks->deadline());
    if (end_at && !supervisor_.stopping()) wake_at = std::min(wake_at, *end_at);
    const auto wait_ms = std::chrono::ceil<std::chrono::milliseconds>(wake_at - now).count();
    std::vector<pollfd> fds = {
        {signal_fd_, POLLIN, 0}, {wake_[0], POLLIN, 0}, {keyboard_ ? 0 : -1, POLLIN, 0}};
    std::vector<Stream*> polled;
    for (auto& s : streams_)
      if (s.fd >= 0) fds.push_back({s.fd, POLLIN, 0}), polled.push_back(&s);
    for (const StuckReport& r : stuck_)
      for (int fd : r.stacks->fds()) fds.push_back({fd, POLLIN, 0});
    const int ready = ::poll(fds.data(), fds.size(), static_cast<int>(std::max<long long>(0, wait_ms)));
    if (ready < 0 && errno != EINTR) {
      launcher_message(std::string("poll: ") + std::strerror(errno), true);
      supervisor_.request_stop(Clock::now(), "internal error");
    }
    now = Clock::now();
    for (StuckReport& r : stuck_) r.stacks->read();
    finish_stuck_reports(now, false);
    if (ready <= 0) continue;

    // Output first, so lines a process wrote before dying are shown before its exit.
    for (std::size_t k = 0; k < polled.size(); ++k)
      if (fds[3 + k].revents) read_stream(*polled[k]);
    streams_.erase(std::remove_if(streams_.begin(), streams_.end(), [](const Stream& s) { return s.fd < 0; }),
                   streams_.end());
    if (fds[0].revents & POLLIN) {
      signalfd_siginfo info;
      while (::read(signal_fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
        const int sig = static_cast<int>(info.ssi_signo);
        if (sig == SIGCHLD) {
          reap(now);
        } else if (sig == SIGUSR1) {
          print_table(now);
        } else if (!supervisor_.stopping()) {
          supervisor_.request_stop(now, signal_name(sig) + " received");
        } else {
          supervisor_.escalate(now);
        }
      }
      reap(now);  // SIGCHLDs coalesce; never leave a zombie for the next round
    }
    if (fds[1].revents & POLLIN) {
      char buffer[256];
      while (::read(wake_[0], buffer, sizeof buffer) > 0) {
      }
      std::vector<Health> health;
      {
        std::lock_guard<std::mutex> lock(health_mutex_);
        health.swap(health_);
      }
      for (const auto& h : health) supervisor_.on_health(h.process, h.level, h.message, now);
    }
    if (keyboard_ && fds[2].revents) {
      char key = 0;
      const ssize_t n = ::read(0, &key, 1);
      if (n <= 0)
        keyboard_ = false;
      else if (key == 's' || key == 'S' || key == '\n')
        print_table(now);
      else if ((key == 'q' || key == 'Q') && !supervisor_.stopping())
        supervisor_.request_stop(now, "'q' pressed");
    }
  }

  finish_stuck_reports(Clock::now(), true);
  drain_streams(300);
  kill_leftover_groups();
  const TimePoint now = Clock::now();
  print_events();
  launcher_message("final status after " + fixed(std::chrono::duration<double>(now - begin).count()) + " s:",
                   false);
  print_table(now);
  write_status_file(now);
  if (supervisor_.exit_code() == 0) {
    launcher_message("all " + std::to_string(d.processes.size()) + " processes ended cleanly", false);
  } else {
    for (const auto& f : supervisor_.failures()) launcher_message("FAILED " + f, true);
  }
  std::error_code ec;
  if (!pid_file_.empty()) fs::remove(pid_file_, ec);
  return supervisor_.exit_code();
}

}  // namespace msl::launcher
