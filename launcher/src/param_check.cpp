#include "msl/launcher/param_check.hpp"

#include <algorithm>
#include <sstream>

namespace msl::launcher {

namespace {

// The key of "... key 'a.b': reason", and the reason after it.
bool split_key(const std::string& text, std::string* key, std::string* reason) {
  const std::string marker = "key '";
  const auto at = text.find(marker);
  if (at == std::string::npos) return false;
  const auto end = text.find('\'', at + marker.size());
  if (end == std::string::npos) return false;
  *key = text.substr(at + marker.size(), end - at - marker.size());
  *reason = text.substr(end + 1);
  while (!reason->empty() && (reason->front() == ':' || reason->front() == ' ')) reason->erase(0, 1);
  return true;
}

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

bool takes_check_params(const ProcessSpec& process) { return process.node_options; }

bool checked_after_setup(const ProcessSpec& process) {
  return takes_check_params(process) &&
         std::any_of(process.depends_on.begin(), process.depends_on.end(),
                     [](const Dependency& d) { return d.condition == Condition::kCompleted; });
}

std::vector<Diagnostic> diagnose_check(const Deployment& d, const ProcessSpec& p, const CheckRun& run) {
  std::vector<Diagnostic> out;
  if (run.exit_code == 0) return out;
  const std::string prefix = "processes." + p.name;
  const std::string tool = base_name(p.resolved_executable.empty() ? p.executable : p.resolved_executable);
  const auto line_of = [&p](const char* key) {
    return p.key_lines.count(key) ? p.key_lines.at(key) : p.line;
  };
  std::istringstream lines(run.output);
  std::string line;
  const std::string marker = "configuration error: ";
  while (std::getline(lines, line)) {
    const auto at = line.find(marker);
    if (at == std::string::npos) continue;
    const std::string text = line.substr(at + marker.size());
    std::string key, reason;
    const bool has_key = split_key(text, &key, &reason);
    // Which given value it is about: a --set (from params) or the config file.
    const bool from_set = text.rfind("--set ", 0) == 0;
    const bool from_config = !p.config.empty() && text.rfind(p.config + ":", 0) == 0;
    if (from_config) {
      out.push_back({d.source, line_of("config"), prefix + ".config", text + " (" + tool + ")"});
      continue;
    }
    if (has_key) {
      const auto given =
          std::find_if(p.params.begin(), p.params.end(), [&key](const auto& kv) { return kv.first == key; });
      if (given != p.params.end()) {
        const std::size_t i = static_cast<std::size_t>(given - p.params.begin());
        const int l = i < p.param_lines.size() ? p.param_lines[i] : line_of("params");
        out.push_back({d.source, l, prefix + ".params." + key, reason + " (" + tool + ")"});
        continue;
      }
      if (!from_set) {  // a key the deployment does not give (required, or a combination of keys)
        out.push_back({d.source, p.line, prefix + ".params." + key, reason + " (" + tool + ")"});
        continue;
      }
    }
    out.push_back({d.source, p.line, prefix, text + " (" + tool + ")"});
  }
  if (out.empty()) {
    std::string first = run.output.substr(0, run.output.find('\n'));
    if (first.empty()) first = run.exit_code < 0 ? "did not finish" : "no output";
    out.push_back({d.source, p.line, prefix,
                   tool + " --check-params failed (exit " + std::to_string(run.exit_code) + "): " + first});
  }
  return out;
}

std::vector<Diagnostic> check_parameters(
    const Deployment& d, const std::function<std::vector<CheckRun>(const std::vector<Command>&)>& run) {
  std::vector<Command> commands;
  std::vector<const ProcessSpec*> checked;
  for (const auto& p : d.processes) {
    if (!takes_check_params(p) || checked_after_setup(p)) continue;
    Command c = build_command(d, p);
    c.argv.push_back("--check-params");
    commands.push_back(std::move(c));
    checked.push_back(&p);
  }
  const std::vector<CheckRun> runs = commands.empty() ? std::vector<CheckRun>{} : run(commands);
  std::vector<Diagnostic> out;
  for (std::size_t i = 0; i < checked.size() && i < runs.size(); ++i) {
    auto e = diagnose_check(d, *checked[i], runs[i]);
    out.insert(out.end(), e.begin(), e.end());
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Diagnostic& a, const Diagnostic& b) { return a.line < b.line; });
  return out;
}

std::vector<Diagnostic> check_process(
    const Deployment& d, const ProcessSpec& p,
    const std::function<std::vector<CheckRun>(const std::vector<Command>&)>& run) {
  Command c = build_command(d, p);
  c.argv.push_back("--check-params");
  const std::vector<CheckRun> runs = run({c});
  return runs.empty() ? std::vector<Diagnostic>{} : diagnose_check(d, p, runs[0]);
}

}  // namespace msl::launcher
