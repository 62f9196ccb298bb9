// msl-eval DATASET_DIR [--out DIR] [--config-dir DIR] [--set COMPONENT.KEY=VALUE]... [--match-radius M]
// Runs ball detector, nav fuser and trajectory estimator cores on a DATASET.md folder as fast as the CPU
// allows and writes tracks.csv, metrics.json and report.html into the output folder; prints the
// msl_sim_report table. A team folder (team.yaml, DATASET.md "Team datasets") runs every robot's pipeline
// alone and the team estimator's core on their observations: the same files per robot and for the team
// under --out, and a table comparing each robot alone with the fused track (comparison.txt). Exit codes: 0
// done, 1 unusable dataset or unwritable output, 2 bad arguments or configuration (file, line and key named).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ball_detector_node.hpp"
#include "estimator_params.hpp"
#include "msl/common/install_paths.hpp"
#include "msl/evaluation/html_report.hpp"
#include "msl/evaluation/offline_metrics.hpp"
#include "msl/evaluation/offline_run.hpp"
#include "msl/evaluation/offline_team.hpp"
#include "nav_fuser_params.hpp"
#include "team_params.hpp"

namespace fs = std::filesystem;

namespace {

const char* kUsage =
    "usage: msl-eval DATASET_DIR [--out DIR] [--config-dir DIR] [--set COMPONENT.KEY=VALUE]...\n"
    "                [--match-radius M] [--quiet]\n"
    "  DATASET_DIR   a dataset folder (ASL/EuRoC layout + joints0, see shared/design/DATASET.md), or a team\n"
    "                folder (team.yaml + one dataset per robot): OUT/<robot>/ and OUT/team/, comparison.txt\n"
    "  --out DIR     output folder (default DATASET_DIR/eval): tracks.csv, metrics.json, report.html\n"
    "  --config-dir  folder of ball_detector.yaml, nav_fuser.yaml, trajectory_estimator.yaml\n"
    "                (and team_estimator.yaml for a team)\n"
    "                (default " MSL_CONFIG_DIR
    ")\n"
    "  --set         override one key, e.g. --set trajectory_estimator.ml.min_measurements=8\n"
    "  --match-radius  a confirmed track this close to the true ball follows it [m] (default 1.0)\n"
    "The dataset's own sensor files override the nav fuser config: robot.yaml (initial pose),\n"
    "joints0/sensor.yaml (wheels), imu0/sensor.yaml (gyro noise), cam0/sensor.yaml (T_BS camera mount).\n";

bool write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  return static_cast<bool>(out);
}

// tracks.csv, metrics.json and report.html of one run into `dir`; false (said) when one cannot be written.
bool write_outputs(const fs::path& dir, const msl::evaluation::RunResult& run,
                   const msl::evaluation::Metrics& metrics, const msl::evaluation::ReportOptions& report) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  {
    std::ofstream csv(dir / "tracks.csv");
    msl::evaluation::write_tracks_csv(csv, run);
    if (!csv) {
      std::fprintf(stderr, "msl-eval: cannot write %s/tracks.csv\n", dir.string().c_str());
      return false;
    }
  }
  if (!write_file(dir / "metrics.json", msl::evaluation::metrics_json(metrics, run)) ||
      !write_file(dir / "report.html", msl::evaluation::html_report(run, metrics, report))) {
    std::fprintf(stderr, "msl-eval: cannot write into %s\n", dir.string().c_str());
    return false;
  }
  return true;
}

double data_seconds(const msl::evaluation::RunResult& run) {
  return run.frames.size() > 1 ? msl::to_seconds(run.frames.back().stamp - run.frames.front().stamp) +
                                     1.0 / run.info.camera_rate_hz
                               : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dataset, out_dir, config_dir = msl::install::config_dir(MSL_CONFIG_DIR);
  std::vector<std::string> overrides;
  double match_radius_m = 1.0;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "msl-eval: %s needs a value\n%s", a.c_str(), kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else if (a == "--out") {
      out_dir = value();
    } else if (a == "--config-dir") {
      config_dir = value();
    } else if (a == "--set") {
      overrides.push_back(value());
    } else if (a == "--match-radius") {
      char* end = nullptr;
      const std::string v = value();
      match_radius_m = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(match_radius_m > 0)) {
        std::fprintf(stderr, "msl-eval: --match-radius needs a positive number, got '%s'\n", v.c_str());
        return 2;
      }
    } else if (a == "--quiet") {
      quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "msl-eval: unknown option '%s'\n%s", a.c_str(), kUsage);
      return 2;
    } else if (dataset.empty()) {
      dataset = a;
    } else {
      std::fprintf(stderr, "msl-eval: one dataset folder only ('%s' and '%s')\n", dataset.c_str(), a.c_str());
      return 2;
    }
  }
  if (dataset.empty()) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  if (out_dir.empty()) out_dir = (fs::path(dataset) / "eval").string();

  // The components' own loaders, on the same files the live nodes read.
  msl::ball_detector::NodeConfig detector;
  msl::nav_fuser::NavFuserNodeParams nav;
  msl::trajectory_estimator::EstimatorParams estimator;
  msl::trajectory_estimator::EstimatorNodeParams estimator_node;
  msl::params::ParameterSet detector_set("ball_detector"), nav_set("nav_fuser"),
      estimator_set("trajectory_estimator"), team_set("team_estimator");
  msl::ball_detector::declare_parameters(detector_set, &detector);
  msl::nav_fuser::declare_parameters(nav_set, &nav);
  msl::trajectory_estimator::declare_estimator_params(estimator_set, &estimator, &estimator_node);
  // A team: the team estimator's own file, as msl_team_estimator reads it.
  const bool team = msl::dataset::is_team_dataset(dataset);
  msl::trajectory_estimator::EstimatorParams team_core = msl::team_estimator::team_estimator_params();
  msl::trajectory_estimator::EstimatorNodeParams team_core_node;
  msl::team_estimator::TeamNodeParams team_node;
  msl::trajectory_estimator::declare_estimator_core_params(team_set, &team_core, &team_core_node);
  msl::team_estimator::declare_team_params(team_set, &team_node);
  std::vector<msl::params::ParameterSet*> sets{&detector_set, &nav_set, &estimator_set};
  if (team) sets.push_back(&team_set);
  try {
    for (msl::params::ParameterSet* set : sets)
      set->load_file((fs::path(config_dir) / (set->component() + ".yaml")).string());
    for (const std::string& o : overrides) {
      const auto dot = o.find('.');
      const std::string component = o.substr(0, dot);
      msl::params::ParameterSet* set = component == "ball_detector"          ? &detector_set
                                       : component == "nav_fuser"            ? &nav_set
                                       : component == "trajectory_estimator" ? &estimator_set
                                       : component == "team_estimator"       ? &team_set
                                                                             : nullptr;
      if (!set || dot == std::string::npos) {
        std::fprintf(stderr,
                     "msl-eval: --set '%s': expected ball_detector.KEY=V, nav_fuser.KEY=V, "
                     "trajectory_estimator.KEY=V or team_estimator.KEY=V\n",
                     o.c_str());
        return 2;
      }
      if (set == &team_set && !team) {
        std::fprintf(stderr, "msl-eval: --set '%s': %s is not a team folder (no team.yaml)\n", o.c_str(),
                     dataset.c_str());
        return 2;
      }
      set->apply_override(o.substr(dot + 1));
    }
  } catch (const msl::params::ParameterError& e) {
    std::fprintf(stderr, "msl-eval: %s\n", e.what());
    return 2;
  }
  try {
    msl::nav_fuser::finalize(&nav);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msl-eval: nav_fuser.robot: %s\n", e.what());
    return 2;
  }
  try {
    msl::trajectory_estimator::finish_estimator_params(&estimator_node, &estimator);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msl-eval: trajectory_estimator.robot: %s\n", e.what());
    return 2;
  }
  try {
    msl::trajectory_estimator::finish_estimator_params(&team_core_node, &team_core);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msl-eval: team_estimator.robot: %s\n", e.what());
    return 2;
  }

  msl::evaluation::OfflineConfig config;
  config.detector = detector.detector;
  config.detector_calibrated = detector.use_camera_info;
  config.estimator = estimator;
  config.nav = nav.core;
  msl::evaluation::ReportOptions report;
  report.field_length_m = estimator.tracker.field_length_m;
  report.field_width_m = estimator.tracker.field_width_m;
  if (team) {
    msl::evaluation::TeamOfflineConfig team_config;
    team_config.robot = config;
    team_config.team.latency_s = team_node.latency_s;
    team_config.team.robot_timeout_s = team_node.robot_timeout_s;
    team_config.team.estimator = team_core;
    const auto sigmas =
        msl::trajectory_estimator::observation_pose_sigmas(estimator_node, estimator.measurement);
    team_config.pose_covariance.diagonal() << sigmas.position_m * sigmas.position_m,
        sigmas.position_m * sigmas.position_m, sigmas.heading_rad * sigmas.heading_rad;
    const auto start = std::chrono::steady_clock::now();
    msl::evaluation::TeamRunResult run;
    try {
      run = msl::evaluation::run_team_dataset(dataset, team_config);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "msl-eval: %s\n", e.what());
      return 1;
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (const auto& u : run.team.unreadable) std::fprintf(stderr, "msl-eval: skipped: %s\n", u.c_str());
    const msl::evaluation::TeamMetrics metrics = msl::evaluation::compute_team_metrics(run, match_radius_m);
    for (std::size_t r = 0; r < run.robots.size(); ++r)
      if (!write_outputs(fs::path(out_dir) / run.layout.robots[r].name, run.robots[r], metrics.robots[r],
                         report))
        return 1;
    if (!write_outputs(fs::path(out_dir) / "team", run.team, metrics.team, report)) return 1;
    const std::string comparison = msl::evaluation::team_comparison(run, metrics);
    if (!write_file(fs::path(out_dir) / "comparison.txt", comparison)) {
      std::fprintf(stderr, "msl-eval: cannot write %s/comparison.txt\n", out_dir.c_str());
      return 1;
    }
    if (!quiet) {
      const auto& c = run.counters;
      std::printf("msl-eval: team of %zu robots, %.2f s of data in %.2f s\n", run.robots.size(),
                  data_seconds(run.team), wall_s);
      for (std::size_t r = 0; r < run.robots.size(); ++r)
        std::printf(
            "msl-eval: %s: %zu frames, %zu processed, %zu tracks confirmed, %zu false (clock offset %.3f "
            "ms)\n",
            run.layout.robots[r].name.c_str(), run.robots[r].frames.size(),
            static_cast<std::size_t>(metrics.robots[r].detection.frames_processed),
            metrics.robots[r].confirmed_tracks.size(), metrics.robots[r].false_tracks.size(),
            static_cast<double>(run.layout.robots[r].clock_offset_ns) * 1e-6);
      for (std::size_t r = 0; r < run.robots.size(); ++r)
        if (const std::string m = msl::evaluation::describe(metrics.robots[r].measurement); !m.empty())
          std::printf("msl-eval: %s: %s\n", run.layout.robots[r].name.c_str(), m.c_str());
      std::printf("msl-eval: team: %llu frames fused, %llu late, %zu tracks confirmed, %zu false\n",
                  static_cast<unsigned long long>(c.frames_released),
                  static_cast<unsigned long long>(c.frames_late), metrics.team.confirmed_tracks.size(),
                  metrics.team.false_tracks.size());
      if (run.team.frames_unreadable)
        std::printf("msl-eval: %zu images unreadable and skipped (named above and in metrics.json)\n",
                    run.team.frames_unreadable);
      if (metrics.team.has_truth)
        std::printf("msl-eval: each robot alone and the team (frames are camera periods):\n%s",
                    comparison.c_str());
      else
        std::printf("msl-eval: no ground truth (ball0/data.csv at the top): flight metrics skipped\n");
      std::printf("msl-eval: wrote %s/{", out_dir.c_str());
      for (const auto& r : run.layout.robots) std::printf("%s/,", r.name.c_str());
      std::printf("team/,comparison.txt}\n");
    }
    return 0;
  }
  try {
    msl::evaluation::apply_dataset(msl::evaluation::load_dataset_info(dataset), &config.nav);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msl-eval: %s\n", e.what());
    return 1;
  }

  const auto start = std::chrono::steady_clock::now();
  msl::evaluation::RunResult run;
  try {
    run = msl::evaluation::run_dataset(dataset, config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msl-eval: %s\n", e.what());
    return 1;
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const auto& u : run.unreadable) std::fprintf(stderr, "msl-eval: skipped: %s\n", u.c_str());
  const msl::evaluation::Metrics metrics = msl::evaluation::compute_metrics(run, match_radius_m);
  if (!write_outputs(out_dir, run, metrics, report)) return 1;

  const double data_s = data_seconds(run);
  if (!quiet) {
    std::printf(
        "msl-eval: %zu frames (%.2f s of data) in %.2f s (%.1fx real time); %zu tracks confirmed, %zu "
        "false\n",
        run.frames.size(), data_s, wall_s, wall_s > 0 ? data_s / wall_s : 0.0,
        metrics.confirmed_tracks.size(), metrics.false_tracks.size());
    if (run.frames_unreadable)
      std::printf("msl-eval: %zu images unreadable and skipped (named above and in metrics.json)\n",
                  run.frames_unreadable);
    if (const std::string m = msl::evaluation::describe(metrics.measurement); !m.empty())
      std::printf("msl-eval: %s\n", m.c_str());
    if (metrics.has_truth)
      std::printf("msl-eval: %llu /ball/tracks frames\n%s",
                  static_cast<unsigned long long>(metrics.detection.frames_processed), metrics.table.c_str());
    else
      std::printf("msl-eval: no ground truth (ball0/data.csv): flight metrics skipped\n");
    std::printf("msl-eval: wrote %s/{tracks.csv,metrics.json,report.html}\n", out_dir.c_str());
  }
  return 0;
}
