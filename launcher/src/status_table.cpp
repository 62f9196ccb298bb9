#include "msl/launcher/status_table.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <sstream>

#include "msl/launcher/command.hpp"
#include "msl/launcher/param_check.hpp"

namespace msl::launcher {
namespace {

std::string fixed(double v, int digits = 1) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

std::string duration_text(double s) {
  if (s < 60) return fixed(s) + "s";
  if (s < 3600)
    return std::to_string(static_cast<int>(s / 60)) + "m" + std::to_string(static_cast<int>(s) % 60) + "s";
  return std::to_string(static_cast<int>(s / 3600)) + "h" + std::to_string(static_cast<int>(s / 60) % 60) +
         "m";
}

std::string respawn_text(const RespawnSpec& r) {
  if (r.policy == RespawnPolicy::kNever) return "never";
  std::string out = std::string(to_string(r.policy)) + " (max_retries " +
                    (r.max_retries < 0 ? std::string("unlimited") : std::to_string(r.max_retries)) +
                    ", delay " + fixed(r.delay_s, 2) + " s x" + fixed(r.backoff, 1) + " up to " +
                    fixed(r.max_delay_s) + " s)";
  return out;
}

// Columns padded to their widest cell.
std::string table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& row : rows)
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (width.size() <= c) width.push_back(0);
      width[c] = std::max(width[c], row[c].size());
    }
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size()) line += std::string(width[c] - row[c].size() + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

}  // namespace

std::string format_plan(const Deployment& d) {
  std::ostringstream os;
  os << "deployment '" << d.name << "' from " << d.source << "\n";
  os << "  namespace " << (d.ns.empty() ? "(none)" : d.ns) << ", domain_id " << d.domain_id
     << ", dds_profile " << (d.dds_profile.empty() ? "(none)" : d.dds_profile) << "\n";
  os << "  log_dir " << d.log_dir << "\n";
  if (!d.variables.empty()) {
    os << "  variables:";
    for (const auto& [k, v] : d.variables) os << " " << k << "=" << v;
    os << "\n";
  }
  os << "start order:\n";
  const auto order = start_order(d);
  int n = 0;
  for (std::size_t i : order) {
    const ProcessSpec& p = d.processes[i];
    const Command c = build_command(d, p);
    os << "  " << ++n << ". " << p.name << (p.required ? " (required)" : "") << "\n";
    os << "     command: " << shell_quote(c.argv)
       << (p.resolved_executable.empty() ? "   <-- executable not found" : "") << "\n";
    if (!c.working_dir.empty()) os << "     working_dir: " << c.working_dir << "\n";
    os << "     env:";
    for (const auto& [k, v] : c.env) os << " " << k << "=" << v;
    os << "\n";
    if (!p.depends_on.empty()) {
      os << "     depends_on:";
      for (const auto& dep : p.depends_on) os << " " << dep.name << " (" << to_string(dep.condition) << ")";
      os << "\n";
    }
    if (p.health.enabled)
      os << "     health: /diagnostics status of node '" << p.health.node << "' OK within "
         << fixed(p.health.timeout_s) << " s\n";
    if (takes_check_params(p))
      os << "     parameters: checked with --check-params "
         << (checked_after_setup(p) ? "right before it starts (after its setup step)"
                                    : "before anything starts")
         << "\n";
    os << "     respawn: " << respawn_text(p.respawn) << "\n";
    os << "     stop: SIGINT, SIGTERM after " << fixed(p.stop_timeout_s) << " s, SIGKILL after a further "
       << fixed(p.kill_timeout_s) << " s\n";
  }
  os << "stop order (each after its dependents have exited):";
  for (auto it = order.rbegin(); it != order.rend(); ++it) os << " " << d.processes[*it].name;
  os << "\n";
  return os.str();
}

std::string format_status_table(const Supervisor& sup, TimePoint now) {
  const Deployment& d = sup.deployment();
  std::vector<std::vector<std::string>> rows = {
      {"NAME", "STATE", "PID", "UPTIME", "RESTARTS", "HEALTH", "DETAIL"}};
  for (std::size_t i : sup.order()) {
    const ProcessStatus& s = sup.status()[i];
    const ProcessSpec& p = d.processes[i];
    const bool alive =
        (s.state == ProcessState::kRunning || s.state == ProcessState::kStopping) && s.pid != 0;
    std::string health = "-";
    if (p.health.enabled) {
      if (!alive)
        health = "-";
      else if (!s.last_heartbeat)
        health = "no heartbeat";
      else {
        const double age = std::chrono::duration<double>(now - *s.last_heartbeat).count();
        static constexpr const char* kLevels[] = {"OK", "WARN", "ERROR", "STALE"};
        health = (s.health_level >= 0 && s.health_level <= 3 ? kLevels[s.health_level] : "?") +
                 std::string(" ") + fixed(age) + "s ago";
        if (age > 3.0) health += " (late)";  // heartbeats come every second
      }
    }
    std::string detail = s.detail;
    if (s.state == ProcessState::kBackoff)
      detail += " (in " + fixed(std::max(0.0, std::chrono::duration<double>(s.next_start_at - now).count())) +
                " s)";
    if (s.state == ProcessState::kStopping)
      detail += " " + fixed(std::chrono::duration<double>(now - s.stop_signal_at).count()) + " s ago";
    rows.push_back({p.name, to_string(s.state), alive ? std::to_string(s.pid) : "-",
                    alive ? duration_text(std::chrono::duration<double>(now - s.started_at).count()) : "-",
                    std::to_string(std::max(0, s.starts - 1)), health, detail});
  }
  return table(rows);
}

}  // namespace msl::launcher
