// msl_scene_export SCENARIO OUT_DIR [--duration S] [--time-zero-ns T]: writes a scenario as a dataset folder.
// msl_scene_export SCENARIO --robot-description FILE: writes the scenario's robot (config/robots form).
// msl_scene_export --team OUT_DIR SCENARIO1 SCENARIO2... [--duration S] [--time-zero-ns T]
//                  [--clock-offset-ns ROBOT=NS]...: a team dataset, robots robot1, robot2, ... (DATASET.md).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <filesystem>
#include <fstream>

#include "msl/scene/dataset_export.hpp"
#include "msl/scene/robot_of_scenario.hpp"

namespace {

// The options after the positional arguments; files named are appended to `positional`. False (said) for a
// bad one; --clock-offset-ns only with `team`.
struct ExportArgs {
  double duration_s = 0.0;
  msl::TimeNs time_zero_ns = 0;
  std::vector<std::pair<std::string, msl::TimeNs>> offsets;
  std::vector<std::string> positional;
};
bool parse_args(int argc, char** argv, int first, bool team, ExportArgs* out) {
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--duration" && i + 1 < argc) {
      out->duration_s = std::atof(argv[++i]);
    } else if (a == "--time-zero-ns" && i + 1 < argc) {
      out->time_zero_ns = std::atoll(argv[++i]);
    } else if (team && a == "--clock-offset-ns" && i + 1 < argc) {
      const std::string v = argv[++i];
      const auto eq = v.find('=');
      char* end = nullptr;
      const long long ns = eq == std::string::npos ? 0 : std::strtoll(v.c_str() + eq + 1, &end, 10);
      if (eq == std::string::npos || end == v.c_str() + eq + 1 || *end != '\0') {
        std::fprintf(stderr, "msl_scene_export: --clock-offset-ns needs ROBOT=NS, got '%s'\n", v.c_str());
        return false;
      }
      out->offsets.emplace_back(v.substr(0, eq), ns);
    } else if (!team || (!a.empty() && a[0] == '-')) {
      std::fprintf(stderr, "msl_scene_export: unknown argument '%s'\n", a.c_str());
      return false;
    } else {
      out->positional.push_back(a);
    }
  }
  return true;
}

int export_team(int argc, char** argv) {
  const std::string out_dir = argv[2];
  ExportArgs args;
  if (!parse_args(argc, argv, 3, true, &args)) return 2;
  const std::vector<std::string>& scenarios = args.positional;
  if (scenarios.empty()) {
    std::fprintf(stderr, "msl_scene_export: --team needs OUT_DIR and at least one scenario\n");
    return 2;
  }
  try {
    std::vector<std::unique_ptr<msl::scene::SceneSimulator>> sims;
    std::vector<msl::scene::TeamExportRobot> robots;
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      sims.push_back(std::make_unique<msl::scene::SceneSimulator>(msl::scene::load_scenario(scenarios[i])));
      robots.push_back({"robot" + std::to_string(i + 1), sims.back().get(), 0});
    }
    for (const auto& [name, ns] : args.offsets) {
      const std::string robot = name;
      const auto r =
          std::find_if(robots.begin(), robots.end(), [&](const auto& x) { return x.name == robot; });
      if (r == robots.end()) {
        std::fprintf(stderr, "msl_scene_export: --clock-offset-ns: no robot '%s' (robot1..robot%zu)\n",
                     name.c_str(), robots.size());
        return 2;
      }
      r->clock_offset_ns = ns;
    }
    const auto summaries =
        msl::scene::export_team_dataset(robots, out_dir, args.duration_s, args.time_zero_ns);
    for (std::size_t i = 0; i < summaries.size(); ++i)
      std::printf("msl_scene_export: %s (%s): wrote %zu frames, %zu imu and joint samples\n",
                  robots[i].name.c_str(), scenarios[i].c_str(), summaries[i].frames,
                  summaries[i].imu_samples);
    std::printf("msl_scene_export: team of %zu robots in %s\n", robots.size(), out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msl_scene_export: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(
        stderr,
        "usage: %s SCENARIO.yaml OUT_DIR [--duration S] [--time-zero-ns T]\n"
        "       %s SCENARIO.yaml --robot-description FILE\n"
        "       %s --team OUT_DIR SCENARIO1.yaml SCENARIO2.yaml... [--duration S] [--time-zero-ns T]\n"
        "                 [--clock-offset-ns ROBOT=NS]...\n",
        argv[0], argv[0], argv[0]);
    return 2;
  }
  if (std::string(argv[1]) == "--team") return export_team(argc, argv);
  if (std::string(argv[2]) == "--robot-description") {
    if (argc != 4) {
      std::fprintf(stderr, "msl_scene_export: --robot-description needs FILE\n");
      return 2;
    }
    try {
      const std::string yaml =
          "# robot of scenario " + std::string(argv[1]) + " (msl_scene_export)\n" +
          msl::robot_description::to_yaml(msl::scene::robot_description(msl::scene::load_scenario(argv[1])));
      const std::filesystem::path file(argv[3]);
      std::error_code ec;
      if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
      std::ofstream out(file);
      if (!(out << yaml)) throw std::runtime_error(std::string("cannot write ") + argv[3]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "msl_scene_export: %s\n", e.what());
      return 2;
    }
    return 0;
  }
  ExportArgs args;
  if (!parse_args(argc, argv, 3, false, &args)) return 2;
  try {
    const msl::scene::SceneSimulator sim(msl::scene::load_scenario(argv[1]));
    const auto s = msl::scene::export_dataset(sim, argv[2], args.duration_s, args.time_zero_ns);
    std::printf("msl_scene_export: wrote %zu frames, %zu imu and joint samples to %s\n", s.frames,
                s.imu_samples, argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msl_scene_export: %s\n", e.what());
    return 1;
  }
  return 0;
}
