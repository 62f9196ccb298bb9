// Every process's parameters checked by the executable itself before anything starts: msl-launch runs
// `<command> --check-params` (the common runtime loads --config and every --set against the node's own
// schema, plus the node's own checks, and exits without touching DDS) and maps each error back to the
// deployment line that caused it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "msl/launcher/command.hpp"
#include "msl/launcher/deployment.hpp"

namespace msl::launcher {

/// What one `--check-params` run gave.
struct CheckRun {
  int exit_code = 0;   ///< 0 = parameters ok; -1 = did not finish (timeout, signal, exec failure)
  std::string output;  ///< stdout + stderr
};

/// The processes whose parameters are checked: msl nodes (node_options), which all take --check-params.
bool takes_check_params(const ProcessSpec& process);
/// Such a process that waits for a setup step (condition completed) may need what the step writes: it is
/// checked right before it starts instead of before anything starts.
bool checked_after_setup(const ProcessSpec& process);

/// Maps a failed run of `process` to diagnostics at the deployment line of the key it names: a `--set` of
/// `params` -> that param's line; an error inside its `config` file -> the `config` line (the file's own
/// file:line in the message); anything else -> the process entry. Pure (unit-tested).
std::vector<Diagnostic> diagnose_check(const Deployment& deployment, const ProcessSpec& process,
                                       const CheckRun& run);

/// Runs the check of every such process of `deployment` not checked_after_setup (in parallel, through `run`),
/// returns the problems sorted by line.
std::vector<Diagnostic> check_parameters(
    const Deployment& deployment,
    const std::function<std::vector<CheckRun>(const std::vector<Command>&)>& run);
/// The check of one process (`run` gets one command).
std::vector<Diagnostic> check_process(
    const Deployment& deployment, const ProcessSpec& process,
    const std::function<std::vector<CheckRun>(const std::vector<Command>&)>& run);

/// Runs commands side by side with fork/exec (spawn_process), each at most `timeout_s`. POSIX.
std::vector<CheckRun> run_commands(const std::vector<Command>& commands, double timeout_s);

}  // namespace msl::launcher
