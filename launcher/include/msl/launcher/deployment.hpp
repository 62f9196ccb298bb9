// The deployment file (config/deployments/*.yaml) as a typed structure, its loader and its validator.
// DDS-free. The schema is documented in config/deployments/example.yaml.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace msl::launcher {

/// When a stopped process is started again (ROS 2 launch `respawn`, docker compose `restart`).
enum class RespawnPolicy { kNever, kOnFailure, kAlways };

/// What a dependency must have done before its dependent starts (docker compose `depends_on.condition`).
enum class Condition {
  kStarted,    ///< spawned (exec succeeded)
  kHealthy,    ///< its /diagnostics heartbeat reported level OK
  kCompleted,  ///< exited with code 0 (a setup step)
};

struct Dependency {
  std::string name;
  Condition condition = Condition::kStarted;
  int line = 0;
};

/// Respawn with exponential backoff: the n-th consecutive respawn waits min(delay_s * backoff^(n-1),
/// max_delay_s).
struct RespawnSpec {
  RespawnPolicy policy = RespawnPolicy::kNever;
  int max_retries = 5;          ///< consecutive respawns before giving up (crash loop); -1 = no limit
  double delay_s = 0.5;         ///< first respawn delay [s]
  double backoff = 2.0;         ///< delay factor per consecutive failure
  double max_delay_s = 10.0;    ///< delay cap [s]
  double reset_after_s = 30.0;  ///< a run at least this long [s] resets the consecutive-failure count
};

/// Health = the process's /diagnostics heartbeat (status name = its node name) reports level OK.
struct HealthSpec {
  bool enabled = false;     ///< watched (explicit `health:` or a dependent waits for `healthy`)
  std::string node;         ///< node name in DiagnosticStatus.name (default: the process name)
  double timeout_s = 30.0;  ///< a start that is not healthy after this long [s] fails the deployment
};

/// One process of the deployment, with every relative path already made absolute.
struct ProcessSpec {
  std::string name;
  std::string executable;           ///< as written (a name looked up, or a path)
  std::string resolved_executable;  ///< absolute path, filled by validate()
  std::vector<std::string> args;
  std::string config;                                       ///< passed as `--config FILE`
  std::vector<std::pair<std::string, std::string>> params;  ///< passed as `--set key=value`
  std::vector<int> param_lines;                             ///< line of each of params
  std::map<std::string, std::string> env;
  std::string working_dir;
  std::vector<Dependency> depends_on;
  RespawnSpec respawn;
  bool required = false;        ///< its final exit ends the deployment
  double stop_timeout_s = 5.0;  ///< SIGINT -> SIGTERM [s]
  double kill_timeout_s = 5.0;  ///< SIGTERM -> SIGKILL [s]
  HealthSpec health;
  bool node_options = true;  ///< append `--set node.domain_id=N --set node.namespace=NS` (msl nodes)
  int line = 0;              ///< line of the process entry
  std::map<std::string, int> key_lines;  ///< line of each key given
};

/// DDS Security for every process (SROS2: the ROS_SECURITY_* environment); keystore made by msl-keystore.
struct SecuritySpec {
  bool enabled = false;              ///< `security:` given (and not `enable: false`)
  std::string keystore;              ///< ROS_SECURITY_KEYSTORE, absolute
  std::string strategy = "Enforce";  ///< ROS_SECURITY_STRATEGY: Enforce | Permissive
  int line = 0;
};

struct Deployment {
  std::string source;  ///< the file, for messages
  std::string dir;     ///< its directory (absolute): relative paths are relative to it
  std::string name;
  std::string ns;           ///< ROS namespace of every process ("" = none)
  int domain_id = 0;        ///< DDS domain of every process (ROS_DOMAIN_ID)
  std::string dds_profile;  ///< FASTRTPS_DEFAULT_PROFILES_FILE for every process ("" = none)
  std::map<std::string, std::string> env;
  SecuritySpec security;
  std::string log_dir;  ///< relative to the current directory (a CLI path), not to the file
  std::map<std::string, std::string> variables;  ///< final values of every variable used
  std::vector<ProcessSpec> processes;
  std::map<std::string, int> key_lines;
};

/// One configuration problem: text() is "<source>:<line>: key '<key>': <reason>" (the msl::params format).
struct Diagnostic {
  std::string source;
  int line = 0;
  std::string key;
  std::string message;
  std::string text() const;
};

/// Where variable values come from besides the file's `variables:` defaults.
struct LoadOptions {
  /// `--set key=value`: a global key (name, namespace, domain_id, dds_profile, log_dir) overrides it, any
  /// other key sets a variable. Later wins.
  std::vector<std::pair<std::string, std::string>> overrides;
  /// The environment (injected so tests do not depend on the real one); nullptr = none.
  std::function<std::optional<std::string>(const std::string&)> getenv;
  /// Wall clock at launch [ns], the builtin ${LAUNCH_TIME_NS}: one time base every process of a run can share
  /// (e.g. the simulated scenario's time zero). Injected so loading stays deterministic in tests.
  std::int64_t launch_time_ns = 0;
};

struct LoadResult {
  Deployment deployment;
  std::vector<Diagnostic> errors;  ///< sorted by line; empty = usable
};

/// Parses a deployment file: YAML errors, unknown keys, wrong types and values, variables, duplicate names,
/// unknown or cyclic dependencies. Does not look at the file system beyond reading `path`.
LoadResult load_deployment(const std::string& path, const LoadOptions& options);
/// Same from text; `source` names it in messages and `dir` anchors relative paths.
LoadResult parse_deployment(const std::string& yaml, const std::string& source, const std::string& dir,
                            const LoadOptions& options);

/// Where executables given by name are looked up: `dirs` in order (msl-launch's own folder, the build tree's
/// bin folder), then PATH.
struct ExecutableSearch {
  std::vector<std::string> dirs;
  bool use_path = true;
  std::function<std::optional<std::string>(const std::string&)> getenv;  ///< for PATH; nullptr = none
  /// Absolute path of an executable file `name`, or nullopt.
  std::optional<std::string> find(const std::string& name) const;
  /// "a, b, $PATH" for messages.
  std::string describe() const;
};

/// Checks what exists outside the file (executables, config files, working directories, the DDS profile) and
/// fills resolved_executable. Returns the problems, sorted by line.
std::vector<Diagnostic> validate_environment(Deployment& deployment, const ExecutableSearch& search);

/// Indices of the processes in start order: every process after its dependencies, file order otherwise.
/// Requires an acyclic deployment (load_deployment reports cycles).
std::vector<std::size_t> start_order(const Deployment& deployment);

/// Index of the process `name`, or nullopt.
std::optional<std::size_t> find_process(const Deployment& deployment, const std::string& name);

const char* to_string(RespawnPolicy policy);
const char* to_string(Condition condition);

}  // namespace msl::launcher
