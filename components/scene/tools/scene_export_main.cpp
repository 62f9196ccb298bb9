// msl_scene_export SCENARIO OUT_DIR [--duration S] [--time-zero-ns T]: writes a scenario as a dataset folder.
// msl_scene_export SCENARIO --robot-description FILE: writes the scenario's robot (config/robots form).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include <filesystem>
#include <fstream>

#include "msl/scene/dataset_export.hpp"
#include "msl/scene/robot_of_scenario.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: %s SCENARIO.yaml OUT_DIR [--duration S] [--time-zero-ns T]\n"
                 "       %s SCENARIO.yaml --robot-description FILE\n",
                 argv[0], argv[0]);
    return 2;
  }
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
  double duration_s = 0.0;
  msl::TimeNs time_zero_ns = 0;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--duration" && i + 1 < argc) {
      duration_s = std::atof(argv[++i]);
    } else if (a == "--time-zero-ns" && i + 1 < argc) {
      time_zero_ns = std::atoll(argv[++i]);
    } else {
      std::fprintf(stderr, "unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  try {
    const msl::scene::SceneSimulator sim(msl::scene::load_scenario(argv[1]));
    const auto s = msl::scene::export_dataset(sim, argv[2], duration_s, time_zero_ns);
    std::printf("msl_scene_export: wrote %zu frames, %zu imu and joint samples to %s\n", s.frames,
                s.imu_samples, argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msl_scene_export: %s\n", e.what());
    return 1;
  }
  return 0;
}
