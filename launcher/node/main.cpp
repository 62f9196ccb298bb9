// msl-launch: starts a deployment (config/deployments/*.yaml) and supervises it. See usage() and
// config/deployments/example.yaml.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "health_monitor.hpp"
#include "msl/launcher/command.hpp"
#include "msl/launcher/deployment.hpp"
#include "msl/launcher/param_check.hpp"
#include "msl/launcher/runner.hpp"
#include "msl/launcher/status_table.hpp"
#include "msl/launcher/supervisor.hpp"

namespace fs = std::filesystem;
using namespace msl::launcher;

namespace {

const char* kUsage =
    R"(usage: msl-launch [DEPLOYMENT] [--set key=value]... [--dry-run] [--duration 10s] [--status]

Starts the processes of a deployment file in dependency order and supervises them.
  DEPLOYMENT        a file, or a name in config/deployments (sim, robot, dataset, replay, demo); default: sim
  --set key=value   a variable (${key} in the file), or a global: name, namespace, domain_id, dds_profile, log_dir
  --dry-run         validate (the file, then each node's parameters with its --check-params) and print the
                    plan (commands, environment, order); start nothing
  --duration D      stop after D (10s, 500ms, 2m) as if SIGINT had been received
  --status          print the status table of the deployment running with the same log_dir, then exit
  --no-color        no ANSI colours (also when NO_COLOR is set or stdout is not a terminal)
While running: SIGUSR1 (or 's' on the terminal) prints the status table; SIGINT/SIGTERM (or 'q') stops in
reverse dependency order (SIGINT, then SIGTERM after stop_timeout_s, then SIGKILL after kill_timeout_s);
a second SIGINT skips to the next signal for every process.
Exit code: 0 everything ran and stopped cleanly; 1 a process failed (named above); 2 invalid deployment or usage.
)";

struct Arguments {
  std::string deployment = "sim";
  std::vector<std::pair<std::string, std::string>> overrides;
  bool dry_run = false;
  bool status = false;
  bool colour = true;
  double duration_s = 0;
};

std::optional<std::string> environment(const std::string& name) {
  const char* v = std::getenv(name.c_str());
  return v ? std::optional<std::string>(v) : std::nullopt;
}

std::string self_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

// A path, or a name looked up in the deployments folder of the source tree or of the install tree.
std::string find_deployment(const std::string& arg) {
  std::error_code ec;
  if (fs::is_regular_file(arg, ec) || arg.find('/') != std::string::npos) return arg;
  // Installed first (an installed msl-launch runs the installed files), then the source tree it was built from.
  for (const fs::path& dir :
       {fs::path(self_dir()) / "../share/msl/config/deployments", fs::path(MSL_DEPLOYMENTS_DIR)}) {
    for (const std::string& name : {arg, arg + ".yaml"})
      if (fs::is_regular_file(dir / name, ec)) return (dir / name).lexically_normal().string();
  }
  return arg;
}

std::optional<int> parse_arguments(int argc, char** argv, Arguments* a) {
  bool positional = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const std::string& flag) -> std::optional<std::string> {
      if (arg == flag && i + 1 < argc) return std::string(argv[++i]);
      if (arg.rfind(flag + "=", 0) == 0) return arg.substr(flag.size() + 1);
      return std::nullopt;
    };
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    } else if (arg == "--dry-run") {
      a->dry_run = true;
    } else if (arg == "--status") {
      a->status = true;
    } else if (arg == "--no-color") {
      a->colour = false;
    } else if (auto set = value("--set")) {
      const auto eq = set->find('=');
      if (eq == std::string::npos || eq == 0) {
        std::cerr << "msl-launch: --set expects key=value, got '" << *set << "'\n";
        return 2;
      }
      a->overrides.emplace_back(set->substr(0, eq), set->substr(eq + 1));
    } else if (auto duration = value("--duration")) {
      const auto s = parse_duration(*duration);
      if (!s) {
        std::cerr << "msl-launch: --duration expects e.g. 10s, 500ms or 2m, got '" << *duration << "'\n";
        return 2;
      }
      a->duration_s = *s;
    } else if (arg.rfind("-", 0) == 0 || positional) {
      std::cerr << "msl-launch: unexpected argument '" << arg << "'\n" << kUsage;
      return 2;
    } else {
      a->deployment = arg;
      positional = true;
    }
  }
  return std::nullopt;
}

// --status: the table the running launcher keeps in <log_dir>/status.txt.
int print_status(const Deployment& d) {
  const fs::path dir(d.log_dir);
  int pid = 0;
  std::ifstream(dir / "msl-launch.pid") >> pid;
  std::ifstream status(dir / "status.txt");
  if (!status) {
    std::cerr << "msl-launch: deployment '" << d.name << "' has no status in " << d.log_dir
              << " (never run there)\n";
    return 1;
  }
  std::cout << status.rdbuf();
  const bool running = pid > 0 && ::kill(pid, 0) == 0;
  if (!running) std::cout << "(not running: this is the status it ended with)\n";
  return running ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  if (auto code = parse_arguments(argc, argv, &args)) return *code;
  const std::string path = find_deployment(args.deployment);

  LoadOptions load;
  load.overrides = args.overrides;
  load.getenv = environment;
  load.launch_time_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::system_clock::now().time_since_epoch())
                            .count();
  LoadResult loaded = load_deployment(path, load);
  Deployment& d = loaded.deployment;
  if (args.status) {
    if (!loaded.errors.empty()) {
      for (const auto& e : loaded.errors) std::cerr << e.text() << "\n";
      return 2;
    }
    return print_status(d);
  }

  // Executables by name: beside msl-launch, in the build tree's bin folder, then PATH.
  ExecutableSearch search;
  search.dirs = {self_dir()};
  if (fs::path(MSL_BUILD_BIN_DIR) != fs::path(search.dirs.front())) search.dirs.push_back(MSL_BUILD_BIN_DIR);
  search.getenv = environment;
  std::vector<Diagnostic> errors = loaded.errors;
  if (errors.empty()) errors = validate_environment(d, search);  // a broken file has no trustworthy paths
  // Each node checks its own config + params (its schema, its files), so a misspelt key stops the start here
  // instead of in a respawn loop.
  if (errors.empty())
    errors = check_parameters(d, [](const std::vector<Command>& c) { return run_commands(c, 20.0); });

  if (args.dry_run && loaded.errors.empty()) std::cout << format_plan(d);
  for (const auto& e : errors) std::cerr << e.text() << "\n";
  if (!errors.empty()) {
    std::cerr << "msl-launch: " << errors.size() << " error" << (errors.size() == 1 ? "" : "s") << " in "
              << path << "; nothing started\n";
    return 2;
  }
  if (args.dry_run) return 0;
  // ${LAUNCH_TIME_NS} is a time base the processes share (a scenario's time zero after a start margin): take
  // it now, after the checks, so they do not eat the margin.
  load.launch_time_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::system_clock::now().time_since_epoch())
                            .count();
  loaded = load_deployment(path, load);
  if (!loaded.errors.empty() || !validate_environment(d, search).empty()) {
    std::cerr << "msl-launch: " << path << " changed while it was checked; nothing started\n";
    return 2;
  }

  Supervisor supervisor(d);
  RunOptions options;
  options.duration_s = args.duration_s;
  options.colour = args.colour && ::isatty(1) && !std::getenv("NO_COLOR");
  Runner runner(supervisor, options);  // blocks the signals before any DDS thread exists

  std::unique_ptr<HealthMonitor> health;
  bool watch = false;
  for (const auto& p : d.processes) watch = watch || p.health.enabled;
  if (watch) {
    // The launcher's own participant reads the profile the children get.
    if (!d.dds_profile.empty()) ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", d.dds_profile.c_str(), 1);
    try {
      health = std::make_unique<HealthMonitor>(
          d, [&runner](std::size_t process, int level, const std::string& message) {
            runner.post_health(process, level, message);
          });
    } catch (const std::exception& e) {
      std::cerr << "msl-launch: cannot watch /diagnostics for health checks: " << e.what()
                << "; nothing started\n";
      return 2;
    }
  }
  const int code = runner.run();
  health.reset();
  return code;
}
