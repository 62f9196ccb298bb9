#include "msl/launcher/deployment.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "msl/launcher/variables.hpp"

namespace msl::launcher {
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kGlobalKeys = {"name",        "namespace",   "domain_id",
                                              "dds_profile", "environment", "log_dir",
                                              "variables",   "processes",   "security"};
const std::vector<std::string> kSecurityKeys = {"enable", "keystore", "strategy"};
const std::vector<std::string> kOverridableKeys = {"name", "namespace", "domain_id", "dds_profile",
                                                   "log_dir"};
const std::vector<std::string> kProcessKeys = {
    "name",       "executable", "args",     "config",         "params",         "env",    "working_dir",
    "depends_on", "respawn",    "required", "stop_timeout_s", "kill_timeout_s", "health", "node_options"};
const std::vector<std::string> kRespawnKeys = {"policy",  "max_retries", "delay_s",
                                               "backoff", "max_delay_s", "reset_after_s"};
const std::vector<std::string> kHealthKeys = {"node", "timeout_s"};
const std::vector<std::string> kDependencyKeys = {"name", "condition"};

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = 3;  // only close typos; otherwise list what is allowed
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) best_distance = d, best = c;
  }
  if (!best.empty()) return "did you mean '" + best + "'?";
  std::string all;
  for (const auto& c : candidates) all += (all.empty() ? "" : ", ") + c;
  return "allowed: " + all;
}

bool valid_identifier(const std::string& s, bool allow_dash) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && !(allow_dash && c == '-')) return false;
  return true;
}

std::string absolute_in(const std::string& dir, const std::string& path) {
  if (path.empty() || path.front() == '/')
    return path.empty() ? path : fs::path(path).lexically_normal().string();
  return (fs::path(dir) / path).lexically_normal().string();
}

int line_of(const YAML::Node& n) { return n.Mark().is_null() ? 0 : n.Mark().line + 1; }

// Reads YAML into the model, collecting every problem instead of stopping at the first one.
class Parser {
 public:
  Parser(std::string source, std::vector<Diagnostic>* errors, VariableLookup lookup)
      : source_(std::move(source)), errors_(errors), lookup_(std::move(lookup)) {}

  void error(int line, const std::string& key, const std::string& message) {
    errors_->push_back({source_, line, key, message});
  }

  // The keys of a map with their lines; unknown and repeated keys are reported.
  std::map<std::string, int> keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                                  const std::string& prefix) {
    std::map<std::string, int> lines;
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      const int line = line_of(kv.first);
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        error(line, path, "unknown key; " + suggestion(key, allowed));
      } else if (lines.count(key)) {
        error(line, path, "given twice (first at line " + std::to_string(lines[key]) + ")");
      } else {
        lines[key] = line;
      }
    }
    return lines;
  }

  std::optional<std::string> text(const YAML::Node& n, int line, const std::string& key) {
    if (!n.IsScalar()) {
      error(line, key,
            std::string("expected a scalar, got a ") + (n.IsSequence() ? "sequence"
                                                        : n.IsMap()    ? "map"
                                                                       : "null"));
      return std::nullopt;
    }
    return expand(n.Scalar(), line, key);
  }

  std::optional<std::string> expand(const std::string& raw, int line, const std::string& key) {
    Substitution s = substitute(raw, lookup_);
    used_.insert(s.used.begin(), s.used.end());
    if (!s.error.empty()) {
      error(line, key, s.error);
      return std::nullopt;
    }
    return s.text;
  }

  std::optional<double> number(const std::string& value, int line, const std::string& key, double min,
                               double max) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != value.size() || !std::isfinite(v)) {
      error(line, key, "expected a number, got '" + value + "'");
      return std::nullopt;
    }
    if (v < min || v > max) {
      std::ostringstream os;
      os << "value " << value << " outside [" << min << ", " << max << "]";
      error(line, key, os.str());
      return std::nullopt;
    }
    return v;
  }

  std::optional<double> number(const YAML::Node& n, int line, const std::string& key, double min,
                               double max) {
    auto t = text(n, line, key);
    return t ? number(*t, line, key, min, max) : std::nullopt;
  }

  std::optional<int> integer(const std::string& value, int line, const std::string& key, int min, int max) {
    auto v = number(value, line, key, min, max);
    if (v && std::floor(*v) != *v) {
      error(line, key, "expected an integer, got '" + value + "'");
      return std::nullopt;
    }
    return v ? std::optional<int>(static_cast<int>(*v)) : std::nullopt;
  }

  std::optional<int> integer(const YAML::Node& n, int line, const std::string& key, int min, int max) {
    auto t = text(n, line, key);
    return t ? integer(*t, line, key, min, max) : std::nullopt;
  }

  std::optional<bool> boolean(const YAML::Node& n, int line, const std::string& key) {
    auto t = text(n, line, key);
    if (!t) return std::nullopt;
    if (*t == "true" || *t == "yes" || *t == "on") return true;
    if (*t == "false" || *t == "no" || *t == "off") return false;
    error(line, key, "expected true or false, got '" + *t + "'");
    return std::nullopt;
  }

  std::vector<std::string> list(const YAML::Node& n, int line, const std::string& key) {
    std::vector<std::string> out;
    if (!n.IsSequence()) {
      error(line, key, "expected a sequence, e.g. [a, b]");
      return out;
    }
    for (const auto& e : n)
      if (auto t = text(e, line_of(e) ? line_of(e) : line, key)) out.push_back(*t);
    return out;
  }

  std::map<std::string, std::string> env_map(const YAML::Node& n, int line, const std::string& key) {
    std::map<std::string, std::string> out;
    if (!n.IsMap()) {
      error(line, key, "expected a map of NAME: value");
      return out;
    }
    for (const auto& kv : n) {
      const std::string name = kv.first.Scalar();
      const int l = line_of(kv.first);
      if (!valid_identifier(name, false)) {
        error(l, key + "." + name, "not a valid environment variable name");
        continue;
      }
      if (auto t = text(kv.second, l, key + "." + name)) out[name] = *t;
    }
    return out;
  }

  // Component parameters: nested maps become dotted keys, sequences flow YAML, like msl::params --set.
  void params(const YAML::Node& n, const std::string& prefix, int line, const std::string& key,
              std::vector<std::pair<std::string, std::string>>* out, std::vector<int>* lines) {
    if (!n.IsMap()) {
      error(line, key, "expected a map of parameter: value");
      return;
    }
    for (const auto& kv : n) {
      const std::string name = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
      const int l = line_of(kv.first);
      if (kv.second.IsMap()) {
        params(kv.second, name, l, key, out, lines);
      } else if (kv.second.IsSequence()) {
        std::string flow = "[";
        for (const auto& e : kv.second) {
          auto t = text(e, l, key + "." + name);
          if (t) flow += (flow.size() > 1 ? ", " : "") + *t;
        }
        out->emplace_back(name, flow + "]");
        lines->push_back(l);
      } else if (auto t = text(kv.second, l, key + "." + name)) {
        out->emplace_back(name, *t);
        lines->push_back(l);
      }
    }
  }

  const std::set<std::string>& used() const { return used_; }

 private:
  std::string source_;
  std::vector<Diagnostic>* errors_;
  VariableLookup lookup_;
  std::set<std::string> used_;
};

std::optional<RespawnPolicy> parse_policy(const std::string& s) {
  if (s == "never" || s == "false" || s == "no") return RespawnPolicy::kNever;
  if (s == "on-failure") return RespawnPolicy::kOnFailure;
  if (s == "always" || s == "true") return RespawnPolicy::kAlways;
  return std::nullopt;
}

std::optional<Condition> parse_condition(const std::string& s) {
  if (s == "started") return Condition::kStarted;
  if (s == "healthy") return Condition::kHealthy;
  if (s == "completed") return Condition::kCompleted;
  return std::nullopt;
}

void parse_respawn(Parser& p, const YAML::Node& n, int line, const std::string& key, RespawnSpec* r) {
  auto set_policy = [&](const std::string& s, int l) {
    if (auto policy = parse_policy(s))
      r->policy = *policy;
    else
      p.error(l, key, "'" + s + "' is not one of: never, on-failure, always");
  };
  if (n.IsScalar()) {
    if (auto t = p.text(n, line, key)) set_policy(*t, line);
    return;
  }
  if (!n.IsMap()) {
    p.error(line, key,
            "expected never | on-failure | always, or a map with policy, max_retries, delay_s, ...");
    return;
  }
  const auto lines = p.keys(n, kRespawnKeys, key);
  for (const auto& [k, l] : lines) {
    const YAML::Node v = n[k];
    const std::string path = key + "." + k;
    if (k == "policy") {
      if (auto t = p.text(v, l, path)) set_policy(*t, l);
    } else if (k == "max_retries") {
      if (auto i = p.integer(v, l, path, -1, 1000000)) r->max_retries = *i;
    } else if (k == "delay_s") {
      if (auto d = p.number(v, l, path, 0, 3600)) r->delay_s = *d;
    } else if (k == "backoff") {
      if (auto d = p.number(v, l, path, 1, 100)) r->backoff = *d;
    } else if (k == "max_delay_s") {
      if (auto d = p.number(v, l, path, 0, 86400)) r->max_delay_s = *d;
    } else if (k == "reset_after_s") {
      if (auto d = p.number(v, l, path, 0, 86400)) r->reset_after_s = *d;
    }
  }
  if (r->max_delay_s < r->delay_s) p.error(line, key + ".max_delay_s", "smaller than delay_s");
}

void parse_depends(Parser& p, const YAML::Node& n, int line, const std::string& key,
                   std::vector<Dependency>* out) {
  auto add = [&](const std::string& name, const std::string& condition, int l) {
    Dependency d;
    d.name = name;
    d.line = l;
    if (auto c = parse_condition(condition))
      d.condition = *c;
    else
      p.error(l, key + "." + name,
              "condition '" + condition + "' is not one of: started, healthy, completed");
    out->push_back(d);
  };
  if (n.IsSequence()) {
    for (const auto& e : n) {
      const int l = line_of(e) ? line_of(e) : line;
      if (e.IsScalar()) {
        if (auto t = p.text(e, l, key)) add(*t, "started", l);
      } else if (e.IsMap()) {
        const auto lines = p.keys(e, kDependencyKeys, key);
        if (!lines.count("name")) {
          p.error(l, key, "a dependency needs 'name'");
          continue;
        }
        auto name = p.text(e["name"], lines.at("name"), key + ".name");
        std::optional<std::string> condition = std::string("started");
        if (lines.count("condition"))
          condition = p.text(e["condition"], lines.at("condition"), key + ".condition");
        if (name && condition) add(*name, *condition, l);
      } else {
        p.error(l, key, "expected a process name or {name: ..., condition: ...}");
      }
    }
  } else if (n.IsMap()) {  // docker compose form: {camera: {condition: healthy}} or {camera: healthy}
    for (const auto& kv : n) {
      const int l = line_of(kv.first);
      const std::string name = kv.first.Scalar();
      std::optional<std::string> condition;
      if (kv.second.IsMap()) {
        const auto lines = p.keys(kv.second, {"condition"}, key + "." + name);
        condition = lines.count("condition") ? p.text(kv.second["condition"], lines.at("condition"), key)
                                             : std::optional<std::string>("started");
      } else {
        condition = p.text(kv.second, l, key + "." + name);
      }
      if (condition) add(name, *condition, l);
    }
  } else {
    p.error(line, key, "expected a list of process names or a map name: condition");
  }
}

ProcessSpec parse_process(Parser& p, const YAML::Node& n, const std::string& dir, std::size_t index) {
  ProcessSpec s;
  s.line = line_of(n);
  if (!n.IsMap()) {
    p.error(s.line, "processes", "each process is a map with at least name and executable");
    return s;
  }
  // The name first, so every other message can say which process it is about.
  std::string prefix = "processes[" + std::to_string(index) + "]";
  if (n["name"] && n["name"].IsScalar()) {
    prefix = "processes." + n["name"].Scalar();
  }
  s.key_lines = p.keys(n, kProcessKeys, prefix);
  for (const char* required : {"name", "executable"})
    if (!s.key_lines.count(required)) p.error(s.line, prefix + "." + required, "missing (required)");

  for (const auto& [k, l] : s.key_lines) {
    const YAML::Node v = n[k];
    const std::string key = prefix + "." + k;
    if (k == "name") {
      if (auto t = p.text(v, l, key)) {
        s.name = *t;
        if (!valid_identifier(s.name, true))
          p.error(l, key, "'" + s.name + "' must be letters, digits, _ or -");
      }
    } else if (k == "executable") {
      if (auto t = p.text(v, l, key)) {
        s.executable = *t;
        if (s.executable.empty()) p.error(l, key, "empty");
      }
    } else if (k == "args") {
      s.args = p.list(v, l, key);
    } else if (k == "config") {
      if (auto t = p.text(v, l, key)) s.config = absolute_in(dir, *t);
    } else if (k == "params") {
      p.params(v, "", l, key, &s.params, &s.param_lines);
    } else if (k == "env") {
      s.env = p.env_map(v, l, key);
    } else if (k == "working_dir") {
      if (auto t = p.text(v, l, key)) s.working_dir = absolute_in(dir, *t);
    } else if (k == "depends_on") {
      parse_depends(p, v, l, key, &s.depends_on);
    } else if (k == "respawn") {
      parse_respawn(p, v, l, key, &s.respawn);
    } else if (k == "required") {
      if (auto b = p.boolean(v, l, key)) s.required = *b;
    } else if (k == "stop_timeout_s") {
      if (auto d = p.number(v, l, key, 0, 3600)) s.stop_timeout_s = *d;
    } else if (k == "kill_timeout_s") {
      if (auto d = p.number(v, l, key, 0, 3600)) s.kill_timeout_s = *d;
    } else if (k == "node_options") {
      if (auto b = p.boolean(v, l, key)) s.node_options = *b;
    } else if (k == "health") {
      if (v.IsScalar()) {
        if (auto b = p.boolean(v, l, key)) s.health.enabled = *b;
      } else if (v.IsMap()) {
        s.health.enabled = true;
        const auto lines = p.keys(v, kHealthKeys, key);
        if (lines.count("node"))
          if (auto t = p.text(v["node"], lines.at("node"), key + ".node")) s.health.node = *t;
        if (lines.count("timeout_s"))
          if (auto d = p.number(v["timeout_s"], lines.at("timeout_s"), key + ".timeout_s", 0.1, 86400))
            s.health.timeout_s = *d;
      } else {
        p.error(l, key, "expected true/false or {node: NAME, timeout_s: S}");
      }
    }
  }
  if (s.health.node.empty()) s.health.node = s.name;
  // An executable given as a path is relative to the deployment file; a bare name is looked up later.
  if (s.executable.find('/') != std::string::npos) s.executable = absolute_in(dir, s.executable);
  return s;
}

// Reports every dependency cycle (each back edge of a depth-first search) once.
void check_cycles(const Deployment& d, std::vector<Diagnostic>* errors) {
  const std::size_t n = d.processes.size();
  std::vector<int> colour(n, 0);  // 0 new, 1 on the stack, 2 done
  std::vector<std::size_t> stack;
  std::function<void(std::size_t)> visit = [&](std::size_t i) {
    colour[i] = 1;
    stack.push_back(i);
    for (const auto& dep : d.processes[i].depends_on) {
      const auto j = find_process(d, dep.name);
      if (!j || *j == i) continue;  // reported elsewhere
      if (colour[*j] == 1) {
        std::string cycle;
        auto from = std::find(stack.begin(), stack.end(), *j);
        for (auto it = from; it != stack.end(); ++it) cycle += d.processes[*it].name + " -> ";
        cycle += d.processes[*j].name;
        errors->push_back({d.source, dep.line, "processes." + d.processes[i].name + ".depends_on",
                           "dependency cycle: " + cycle});
      } else if (colour[*j] == 0) {
        visit(*j);
      }
    }
    stack.pop_back();
    colour[i] = 2;
  };
  for (std::size_t i = 0; i < n; ++i)
    if (colour[i] == 0) visit(i);
}

void sort_errors(std::vector<Diagnostic>* errors) {
  std::stable_sort(errors->begin(), errors->end(),
                   [](const Diagnostic& a, const Diagnostic& b) { return a.line < b.line; });
}

}  // namespace

std::string Diagnostic::text() const {
  std::string out = source;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": ";
  if (!key.empty()) out += "key '" + key + "': ";
  return out + message;
}

const char* to_string(RespawnPolicy policy) {
  switch (policy) {
    case RespawnPolicy::kNever:
      return "never";
    case RespawnPolicy::kOnFailure:
      return "on-failure";
    case RespawnPolicy::kAlways:
      return "always";
  }
  return "?";
}

const char* to_string(Condition condition) {
  switch (condition) {
    case Condition::kStarted:
      return "started";
    case Condition::kHealthy:
      return "healthy";
    case Condition::kCompleted:
      return "completed";
  }
  return "?";
}

std::optional<std::size_t> find_process(const Deployment& d, const std::string& name) {
  for (std::size_t i = 0; i < d.processes.size(); ++i)
    if (d.processes[i].name == name) return i;
  return std::nullopt;
}

LoadResult parse_deployment(const std::string& yaml, const std::string& source, const std::string& dir,
                            const LoadOptions& options) {
  LoadResult result;
  Deployment& d = result.deployment;
  auto& errors = result.errors;
  d.source = source;
  d.dir = dir;

  std::map<std::string, std::string> set_globals;
  std::map<std::string, std::string> set_variables;
  for (const auto& [k, v] : options.overrides) {
    const bool global =
        std::find(kOverridableKeys.begin(), kOverridableKeys.end(), k) != kOverridableKeys.end();
    (global ? set_globals : set_variables)[k] = v;
  }

  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    errors.push_back({source, e.mark.line + 1, "", "YAML syntax error: " + e.msg});
    return result;
  }
  if (!root.IsMap()) {
    errors.push_back({source, 1, "", "a deployment is a YAML map with name and processes"});
    return result;
  }

  // Variables: --set beats the environment, which beats the file's defaults (docker compose order).
  std::map<std::string, std::string> file_variables;
  const std::map<std::string, std::string> builtins = {
      {"DEPLOYMENT_DIR", dir}, {"LAUNCH_TIME_NS", std::to_string(options.launch_time_ns)}};
  auto outer_lookup = [&](const std::string& name) -> std::optional<std::string> {
    if (auto it = builtins.find(name); it != builtins.end()) return it->second;
    if (auto it = set_variables.find(name); it != set_variables.end()) return it->second;
    if (options.getenv)
      if (auto v = options.getenv(name)) return v;
    return std::nullopt;
  };
  auto lookup = [&](const std::string& name) -> std::optional<std::string> {
    if (auto v = outer_lookup(name)) return v;
    if (auto it = file_variables.find(name); it != file_variables.end()) return it->second;
    return std::nullopt;
  };
  Parser p(source, &errors, lookup);
  d.key_lines = p.keys(root, kGlobalKeys, "");
  if (d.key_lines.count("variables")) {
    const YAML::Node v = root["variables"];
    const int l = d.key_lines.at("variables");
    if (!v.IsMap()) {
      p.error(l, "variables", "expected a map of NAME: default value");
    } else {
      Parser outer(source, &errors, outer_lookup);  // defaults may use the environment, not each other
      for (const auto& kv : v) {
        const std::string name = kv.first.Scalar();
        if (!valid_identifier(name, false)) {
          p.error(line_of(kv.first), "variables." + name, "not a valid variable name");
          continue;
        }
        if (kv.second.IsNull())
          file_variables[name] = "";
        else if (auto t = outer.text(kv.second, line_of(kv.first), "variables." + name))
          file_variables[name] = *t;
      }
    }
  }

  // A global scalar from --set (line 0 = the command line) or from the file.
  auto global = [&](const std::string& key) -> std::optional<std::pair<std::string, int>> {
    if (auto it = set_globals.find(key); it != set_globals.end()) return std::make_pair(it->second, 0);
    if (!d.key_lines.count(key)) return std::nullopt;
    if (auto t = p.text(root[key], d.key_lines.at(key), key)) return std::make_pair(*t, d.key_lines.at(key));
    return std::nullopt;
  };
  auto global_error = [&](int line, const std::string& key, const std::string& message) {
    errors.push_back({line ? source : "--set", line, key, message});
  };

  if (auto g = global("name")) {
    d.name = g->first;
    if (!valid_identifier(d.name, true))
      global_error(g->second, "name", "'" + d.name + "' must be letters, digits, _ or -");
  } else if (!d.key_lines.count("name")) {
    p.error(1, "name", "missing (required)");
  }
  if (auto g = global("namespace")) {
    d.ns = g->first;
    const bool ok =
        d.ns.empty() || (d.ns.front() == '/' && std::all_of(d.ns.begin(), d.ns.end(), [](char c) {
                           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/';
                         }));
    if (!ok) global_error(g->second, "namespace", "'" + d.ns + "' is not a ROS namespace like /robot1");
  }
  if (auto g = global("domain_id")) {
    std::vector<Diagnostic> local;
    Parser q(g->second ? source : "--set", &local, lookup);
    if (auto i = q.integer(g->first, g->second, "domain_id", 0, 232)) d.domain_id = *i;
    errors.insert(errors.end(), local.begin(), local.end());
  } else if (options.getenv) {
    // Like every msl node: the domain defaults to ROS_DOMAIN_ID.
    if (auto env = options.getenv("ROS_DOMAIN_ID"); env && !env->empty()) {
      Parser q("environment", &errors, lookup);
      if (auto i = q.integer(*env, 0, "ROS_DOMAIN_ID", 0, 232)) d.domain_id = *i;
    }
  }
  if (auto g = global("dds_profile")) d.dds_profile = absolute_in(g->second ? dir : ".", g->first);
  if (auto g = global("log_dir")) d.log_dir = g->first;
  if (d.log_dir.empty()) {
    const auto home = options.getenv ? options.getenv("HOME") : std::nullopt;
    d.log_dir = (home && !home->empty() ? *home + "/.msl/log/" : std::string("/tmp/msl/log/")) +
                (d.name.empty() ? "deployment" : d.name);
  }
  if (d.key_lines.count("environment"))
    d.env = p.env_map(root["environment"], d.key_lines.at("environment"), "environment");
  if (d.key_lines.count("security")) {
    const int line = d.key_lines.at("security");
    const YAML::Node n = root["security"];
    d.security.line = line;
    if (!n.IsMap()) {
      p.error(line, "security", "expected {keystore: DIR, strategy: Enforce|Permissive}");
    } else {
      const auto lines = p.keys(n, kSecurityKeys, "security");
      d.security.enabled = true;
      if (lines.count("enable"))
        if (auto b = p.boolean(n["enable"], lines.at("enable"), "security.enable")) d.security.enabled = *b;
      if (lines.count("keystore")) {
        if (auto t = p.text(n["keystore"], lines.at("keystore"), "security.keystore"))
          d.security.keystore = absolute_in(dir, *t);
      } else if (d.security.enabled) {
        p.error(line, "security.keystore", "missing (required): the keystore made by msl-keystore");
      }
      if (lines.count("strategy"))
        if (auto t = p.text(n["strategy"], lines.at("strategy"), "security.strategy")) {
          d.security.strategy = *t;
          if (*t != "Enforce" && *t != "Permissive")
            p.error(lines.at("strategy"), "security.strategy",
                    "'" + *t + "': expected Enforce or Permissive");
        }
    }
  }

  if (!d.key_lines.count("processes")) {
    p.error(1, "processes", "missing (required): the list of processes to start");
  } else if (!root["processes"].IsSequence() || root["processes"].size() == 0) {
    p.error(d.key_lines.at("processes"), "processes", "expected a non-empty list of processes");
  } else {
    std::size_t index = 0;
    for (const auto& n : root["processes"]) d.processes.push_back(parse_process(p, n, dir, index++));
  }

  // Names are unique; dependencies name existing processes and are acyclic.
  std::map<std::string, int> first_line;
  for (const auto& s : d.processes) {
    if (s.name.empty()) continue;
    const int line = s.key_lines.count("name") ? s.key_lines.at("name") : s.line;
    if (auto it = first_line.find(s.name); it != first_line.end())
      p.error(line, "processes." + s.name + ".name",
              "duplicate process name '" + s.name + "' (first defined at line " + std::to_string(it->second) +
                  ")");
    else
      first_line[s.name] = line;
  }
  std::vector<std::string> names;
  for (const auto& s : d.processes) names.push_back(s.name);
  for (auto& s : d.processes) {
    std::set<std::string> seen;
    for (const auto& dep : s.depends_on) {
      const std::string key = "processes." + s.name + ".depends_on";
      if (dep.name == s.name)
        p.error(dep.line, key, "'" + s.name + "' depends on itself");
      else if (!first_line.count(dep.name))
        p.error(dep.line, key, "unknown process '" + dep.name + "'; " + suggestion(dep.name, names));
      else if (!seen.insert(dep.name).second)
        p.error(dep.line, key, "'" + dep.name + "' listed twice");
    }
  }
  if (first_line.size() == d.processes.size()) check_cycles(d, &errors);

  // A dependency that somebody waits on to be healthy is health-checked even without its own `health:`.
  for (const auto& s : d.processes)
    for (const auto& dep : s.depends_on)
      if (dep.condition == Condition::kHealthy)
        if (auto j = find_process(d, dep.name)) d.processes[*j].health.enabled = true;

  for (const auto& name : p.used())
    if (auto v = lookup(name)) d.variables[name] = *v;
  sort_errors(&errors);
  return result;
}

LoadResult load_deployment(const std::string& path, const LoadOptions& options) {
  std::ifstream in(path);
  if (!in) {
    LoadResult result;
    result.errors.push_back({path, 0, "", "cannot read the deployment file"});
    return result;
  }
  std::stringstream text;
  text << in.rdbuf();
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  return parse_deployment(text.str(), path, absolute.parent_path().lexically_normal().string(), options);
}

std::optional<std::string> ExecutableSearch::find(const std::string& name) const {
  auto executable = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
  };
  if (name.find('/') != std::string::npos)
    return executable(name) ? std::optional<std::string>(name) : std::nullopt;
  std::vector<std::string> all = dirs;
  if (use_path && getenv) {
    if (auto path = getenv("PATH")) {
      std::stringstream ss(*path);
      for (std::string dir; std::getline(ss, dir, ':');)
        if (!dir.empty()) all.push_back(dir);
    }
  }
  for (const auto& dir : all) {
    const fs::path candidate = fs::path(dir) / name;
    if (executable(candidate)) return fs::absolute(candidate).lexically_normal().string();
  }
  return std::nullopt;
}

std::string ExecutableSearch::describe() const {
  std::string out;
  for (const auto& d : dirs) out += (out.empty() ? "" : ", ") + d;
  if (use_path) out += std::string(out.empty() ? "" : ", ") + "$PATH";
  return out;
}

std::vector<Diagnostic> validate_environment(Deployment& d, const ExecutableSearch& search) {
  std::vector<Diagnostic> errors;
  auto line = [](const ProcessSpec& s, const char* key) {
    return s.key_lines.count(key) ? s.key_lines.at(key) : s.line;
  };
  for (auto& s : d.processes) {
    const std::string prefix = "processes." + s.name + ".";
    if (!s.executable.empty()) {
      if (auto found = search.find(s.executable)) {
        s.resolved_executable = *found;
      } else {
        const bool is_path = s.executable.find('/') != std::string::npos;
        errors.push_back(
            {d.source, line(s, "executable"), prefix + "executable",
             is_path ? "'" + s.executable + "' is not an executable file"
                     : "executable '" + s.executable + "' not found (looked in " + search.describe() + ")"});
      }
    }
    std::error_code ec;
    if (!s.config.empty() && !fs::is_regular_file(s.config, ec))
      errors.push_back({d.source, line(s, "config"), prefix + "config", "no such file: " + s.config});
    if (!s.working_dir.empty() && !fs::is_directory(s.working_dir, ec))
      errors.push_back(
          {d.source, line(s, "working_dir"), prefix + "working_dir", "no such directory: " + s.working_dir});
  }
  std::error_code ec;
  if (!d.dds_profile.empty() && !fs::is_regular_file(d.dds_profile, ec))
    errors.push_back({d.source, d.key_lines.count("dds_profile") ? d.key_lines.at("dds_profile") : 0,
                      "dds_profile", "no such file: " + d.dds_profile});
  sort_errors(&errors);
  return errors;
}

std::vector<std::size_t> start_order(const Deployment& d) {
  // Kahn's algorithm, always taking the earliest ready process in file order: deterministic and readable.
  const std::size_t n = d.processes.size();
  std::vector<std::size_t> order;
  std::vector<bool> placed(n, false);
  while (order.size() < n) {
    bool progressed = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (placed[i]) continue;
      const bool ready = std::all_of(d.processes[i].depends_on.begin(), d.processes[i].depends_on.end(),
                                     [&](const Dependency& dep) {
                                       auto j = find_process(d, dep.name);
                                       return !j || placed[*j];
                                     });
      if (ready) {
        placed[i] = true;
        order.push_back(i);
        progressed = true;
        break;
      }
    }
    if (!progressed) break;  // a cycle: load_deployment reported it
  }
  return order;
}

}  // namespace msl::launcher
