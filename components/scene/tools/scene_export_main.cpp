// msl_scene_export SCENARIO OUT_DIR [--duration S] [--time-zero-ns T]: writes a scenario as a dataset folder.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "msl/scene/dataset_export.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml OUT_DIR [--duration S] [--time-zero-ns T]\n", argv[0]);
    return 2;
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
