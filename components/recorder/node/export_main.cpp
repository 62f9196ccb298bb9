// msl-export: a recording as dataset files (DATASET.md).
//   msl-export FILE.mcap --list
//   msl-export FILE.mcap --topic /ball/tracks --csv tracks.csv [--topic T --csv F]...
//   msl-export FILE.mcap --dataset DIR [--nav-config FILE] [--data-only] [--image-topic T] [--imu-topic T]
//              [--joints-topic T] [--camera-info-topic T]
//   msl-export FILE.mcap --team-dataset DIR --robots /robot1,/robot2 [--robot NS=FILE]... [--nav-config FILE]
// --dataset writes a complete DATASET.md folder: the data files, cam0/imu0/joints0 sensor.yaml and robot.yaml
// from the recorded CameraInfo, /tf (or /odom) and stamps, and what no topic carries (wheel geometry, encoder
// resolution, gyro noise) from the nav fuser config (default: this tree's config/nav_fuser.yaml); it prints
// where every value came from. A recording lacking something a dataset needs is an error naming it, and
// nothing is written (--data-only writes the data files alone). --team-dataset writes a team dataset: a
// complete folder per robot from its namespaced topics, the ball truth once at the top, team.yaml.
// Exit 0 on success, 1 on an error, 2 on bad arguments or a bad nav config, 3 when the file is damaged (what
// came before the damage was exported).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "exporter.hpp"
#include "msl/common/install_paths.hpp"

namespace {
int usage(const char* argv0) {
  std::cerr
      << "usage: " << argv0
      << " FILE.mcap [--list] [--topic TOPIC --csv OUT.csv]... [--dataset DIR [--robot FILE] [--nav-config "
         "FILE]"
         " [--data-only] [--image-topic T] [--imu-topic T] [--joints-topic T] [--camera-info-topic T]]\n"
         "       "
      << argv0
      << " FILE.mcap --team-dataset DIR --robots NS1,NS2... [--robot NS=FILE]... [--nav-config FILE]\n"
         "  --team-dataset  a team dataset (DATASET.md): each robot's topics under its namespace (--robots)\n"
         "  --robot       the recorded robot's description (config/robots/*.yaml): wheel geometry, encoder "
         "ticks,\n"
         "                gyro noise that no topic carries (default: the nav fuser config's robot, else its "
         "keys)\n"
         "  --nav-config  nav fuser YAML with the wheel geometry, encoder ticks and gyro noise (default "
      << MSL_CONFIG_DIR << "/nav_fuser.yaml)\n";
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage(argv[0]);
  const std::string file = argv[1];
  msl::recorder::ExportOptions options;
  bool list = false;
  std::string topic;
  std::string nav_config = msl::install::config_dir(MSL_CONFIG_DIR) + "/nav_fuser.yaml";
  std::string robot;
  std::string team_dir;
  std::vector<std::string> team_ns;
  std::map<std::string, std::string> team_robot_files;  // namespace -> robot description
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--list") {
      list = true;
    } else if (a == "--topic") {
      topic = value();
    } else if (a == "--csv") {
      const std::string out = value();
      if (topic.empty() || out.empty()) return usage(argv[0]);
      options.csv.emplace_back(topic, out);
      topic.clear();
    } else if (a == "--dataset") {
      options.dataset_dir = value();
    } else if (a == "--image-topic") {
      options.image_topic = value();
    } else if (a == "--imu-topic") {
      options.imu_topic = value();
    } else if (a == "--joints-topic") {
      options.joints_topic = value();
    } else if (a == "--camera-info-topic") {
      options.camera_info_topic = value();
    } else if (a == "--nav-config") {
      nav_config = value();
    } else if (a == "--robot") {
      robot = value();
      if (const auto eq = robot.find('='); eq != std::string::npos && !robot.empty() && robot[0] == '/') {
        team_robot_files[robot.substr(0, eq)] = robot.substr(eq + 1);
        robot.clear();
      }
    } else if (a == "--team-dataset") {
      team_dir = value();
    } else if (a == "--robots") {
      std::string list = value();
      for (std::size_t start = 0; start <= list.size();) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        if (comma > start) team_ns.push_back(list.substr(start, comma - start));
        start = comma + 1;
      }
    } else if (a == "--data-only") {
      options.data_only = true;
    } else {
      std::cerr << "msl-export: unknown argument '" << a << "'\n";
      return usage(argv[0]);
    }
  }
  msl::recorder::McapReader reader;
  if (!reader.open(file)) {
    std::cerr << "msl-export: " << reader.error() << "\n";
    return 1;
  }
  if (list) {
    std::map<std::uint16_t, std::uint64_t> counts;
    msl::recorder::mcap::MessageView m;
    while (reader.next(&m)) ++counts[m.channel_id];
    for (const auto& [id, c] : reader.channels()) {
      const auto* s = reader.schema(c.schema_id);
      std::printf("%s %s %llu\n", c.topic.c_str(), s ? s->name.c_str() : "-",
                  static_cast<unsigned long long>(counts[id]));
    }
    const bool closed = reader.read_summary().has_value();
    std::printf("status: %s\n", reader.end() == msl::recorder::ReadEnd::kDamaged
                                    ? ("damaged: " + reader.error()).c_str()
                                : closed ? "closed"
                                         : "not closed (no summary)");
    return reader.end() == msl::recorder::ReadEnd::kDamaged ? 3 : 0;
  }
  if (!team_dir.empty()) {
    if (team_ns.empty() || !options.dataset_dir.empty() || !options.csv.empty() || options.data_only) {
      std::cerr << "msl-export: --team-dataset needs --robots and takes no --dataset, --csv or --data-only\n";
      return usage(argv[0]);
    }
    std::vector<msl::recorder::TeamExportRobot> robots;
    for (const std::string& ns : team_ns) {
      const auto file = team_robot_files.find(ns);
      try {
        robots.push_back({ns, msl::recorder::load_sensor_config(
                                  nav_config, file != team_robot_files.end() ? file->second : robot)});
      } catch (const std::exception& e) {
        std::cerr << "msl-export: " << ns << ": --nav-config / --robot: " << e.what() << "\n";
        return 2;
      }
    }
    for (const auto& [ns, file] : team_robot_files)
      if (std::find(team_ns.begin(), team_ns.end(), ns) == team_ns.end()) {
        std::cerr << "msl-export: --robot " << ns << "=" << file << ": " << ns << " is not in --robots\n";
        return 2;
      }
    options.dataset_dir = team_dir;
    options.source_name = file;
    try {
      const auto results = msl::recorder::export_team_recording(reader, options, robots);
      bool damaged = false;
      for (std::size_t r = 0; r < results.size(); ++r) {
        for (const auto& line : results[r].provenance)
          std::printf("msl-export: %s: %s\n", robots[r].ns.c_str(), line.c_str());
        for (const auto& [name, rows] : results[r].rows)
          std::printf("msl-export: %s: %s %llu rows\n", robots[r].ns.c_str(), name.c_str(),
                      static_cast<unsigned long long>(rows));
        damaged = damaged || !results[r].damage.empty();
      }
      std::printf("msl-export: team of %zu robots in %s\n", results.size(), team_dir.c_str());
      if (damaged) {
        std::cerr << "msl-export: damaged recording: " << results.front().damage
                  << " (exported what came before)\n";
        return 3;
      }
    } catch (const std::exception& e) {
      std::cerr << "msl-export: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }
  if (options.csv.empty() && options.dataset_dir.empty()) return usage(argv[0]);
  options.source_name = file;
  if (!options.dataset_dir.empty() && !options.data_only) {
    try {
      options.sensors = msl::recorder::load_sensor_config(nav_config, robot);
    } catch (const std::exception& e) {
      std::cerr << "msl-export: --nav-config: " << e.what() << "\n";
      return 2;
    }
  }
  try {
    const auto r = msl::recorder::export_recording(reader, options);
    for (const auto& line : r.provenance) std::printf("msl-export: %s\n", line.c_str());
    for (const auto& [name, rows] : r.rows)
      std::printf("msl-export: %s %llu rows\n", name.c_str(), static_cast<unsigned long long>(rows));
    if (r.undecodable || r.skipped)
      std::printf("msl-export: %llu undecodable, %llu skipped messages\n",
                  static_cast<unsigned long long>(r.undecodable), static_cast<unsigned long long>(r.skipped));
    if (!r.damage.empty()) {
      std::cerr << "msl-export: damaged recording: " << r.damage << " (exported what came before)\n";
      return 3;
    }
  } catch (const std::exception& e) {
    std::cerr << "msl-export: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
