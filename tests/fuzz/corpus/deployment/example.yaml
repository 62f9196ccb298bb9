# Every key of a deployment file, explained, in a deployment that runs today:
#   msl-launch config/deployments/example.yaml --dry-run     (validate, print the plan)
#   msl-launch config/deployments/example.yaml --duration 10s
# Unknown keys, wrong types, missing executables or files, duplicate names and dependency cycles are all
# reported (file:line: key '...': reason) before anything starts; exit code 2.
#
# Variables: ${VAR} anywhere in a value. Its value comes from `--set VAR=value`, else the environment, else
# `variables:` below; an undefined ${VAR} is an error. ${VAR:-default} falls back when unset or empty,
# ${VAR:?message} makes it mandatory, $$ is a literal $. ${DEPLOYMENT_DIR} is this file's folder.
# `--set` of a global key (name, namespace, domain_id, dds_profile, log_dir) overrides that key instead.
# Relative paths (executable with a '/', config, working_dir, dds_profile) are relative to this file's folder;
# log_dir is relative to the current directory.

name: example                  # required; letters, digits, _ and -
namespace: /example            # ROS namespace of every process ("" or absent = none)
domain_id: ${DOMAIN:-0}        # DDS domain of every process (0-232); absent = ROS_DOMAIN_ID, else 0
# dds_profile: ../dds/profile.xml  # Fast DDS XML profile -> FASTRTPS_DEFAULT_PROFILES_FILE (and node.transport=profile)
# security:                    # DDS Security, SROS2 style: ROS_SECURITY_ENABLE/_KEYSTORE/_STRATEGY for every process
#   keystore: ../keystore      # made by `msl-keystore enclaves KEYSTORE THIS_FILE` (one enclave per node:
#                              # /<namespace>/<node name>, allowed only its own topics)
#   strategy: Enforce          # Enforce: no start without valid files (exit 2); Permissive: warn, run unsecured
#   enable: true               # default when the section is given
environment:                   # added to every process's environment
  MSL_EXAMPLE: "1"
log_dir: ${LOG_DIR:-/tmp/msl/log/example}  # <process>.log, msl-launch.log, status.txt; default ~/.msl/log/<name>
variables:                     # defaults of variables (the environment and --set win)
  DOMAIN: "0"
  RATE_HZ: "30"

processes:                     # required, non-empty; started in dependency order, stopped in reverse
  - name: setup                # required, unique; the [prefix] of its output and its log file name
    executable: /bin/sh        # required: a path, or a name looked up beside msl-launch, in the build tree's
                               # bin folder, then in PATH
    args: [-c, "echo preparing; sleep 0.2"]  # appended last (after --config and --set), so they win
    node_options: false        # not an msl node: do not add --set node.domain_id=N --set node.namespace=NS

  - name: counter
    executable: msl_probe_sub
    # config: ../probe_sub.yaml  # passed as --config FILE (must exist)
    params:                    # passed as --set key=value (nested maps become dotted keys: node.transport)
      timeout_s: 86400
      idle_timeout_s: 600
    env: {MSL_ROLE: counter}   # this process only (wins over `environment`)
    working_dir: .             # absent = msl-launch's current directory
    depends_on:                # a list of names (condition started) or of {name, condition}; or a map name: condition
      - {name: setup, condition: completed}  # started | healthy (its /diagnostics says OK) | completed (exit 0)
    health:                    # watched on /diagnostics; implied (node = process name) when someone waits for healthy
      node: probe_sub          # its DiagnosticStatus name (the node name; the namespace prefix is added)
      timeout_s: 20            # no OK heartbeat within this long after a start fails the deployment
    respawn:                   # or a plain never | on-failure | always (default never)
      policy: on-failure       # never | on-failure (exit code != 0 or a signal) | always
      max_retries: 3           # consecutive respawns before a crash loop is declared (-1 = no limit)
      delay_s: 0.5             # first delay; then x backoff per consecutive failure, capped at max_delay_s
      backoff: 2.0
      max_delay_s: 10
      reset_after_s: 30        # a run this long resets the consecutive count
    required: true             # when it ends for good, the deployment stops (exit 0 only if it exited 0)
    stop_timeout_s: 5          # SIGINT, then SIGTERM after this long
    kill_timeout_s: 5          # then SIGKILL after this long

  - name: camera
    executable: msl_probe_pub
    params: {rate_hz: "${RATE_HZ}", duration_s: 0}
    depends_on: {counter: healthy}   # the docker compose map form
    respawn: on-failure
