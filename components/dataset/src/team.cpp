#include "msl/dataset/team.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace msl::dataset {

namespace fs = std::filesystem;

namespace {

std::string where(const fs::path& file, const YAML::Node& n) {
  return file.string() + ":" + std::to_string(n.Mark().line + 1);
}

bool plain_name(const std::string& s) {
  return !s.empty() && s != "." && s != ".." && s.find('/') == std::string::npos &&
         s.find('\\') == std::string::npos;
}

}  // namespace

bool is_team_dataset(const std::string& root) { return fs::is_regular_file(fs::path(root) / kTeamFile); }

TeamLayout read_team(const std::string& root) {
  TeamLayout layout;
  layout.root = root;
  if (!is_team_dataset(root)) {
    std::string name = fs::path(root).lexically_normal().filename().string();
    if (name.empty()) name = fs::path(root).lexically_normal().parent_path().filename().string();
    layout.robots.push_back({name.empty() ? "robot" : name, root, 0});
    layout.truth_root = root;
    return layout;
  }
  layout.team = true;
  layout.truth_root = root;
  const fs::path file = fs::path(root) / kTeamFile;
  YAML::Node y;
  try {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    y = YAML::Load(ss.str());
  } catch (const YAML::Exception& e) {
    throw DatasetError(file.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!y.IsMap()) throw DatasetError(file.string() + ": expected keys robots and clock_offset_ns");
  for (const auto& kv : y) {
    const std::string key = kv.first.Scalar();
    if (key != "robots" && key != "clock_offset_ns")
      throw DatasetError(where(file, kv.first) + ": unknown key '" + key + "' (robots, clock_offset_ns)");
  }
  const YAML::Node robots = y["robots"];
  if (!robots || !robots.IsSequence() || robots.size() == 0)
    throw DatasetError(file.string() + ": key 'robots': a list of the robots' folders is required");
  for (const auto& r : robots) {
    const std::string name = r.IsScalar() ? r.Scalar() : "";
    if (!plain_name(name))
      throw DatasetError(where(file, r) + ": key 'robots': '" + name + "' is not a folder name");
    if (std::any_of(layout.robots.begin(), layout.robots.end(),
                    [&](const TeamRobot& t) { return t.name == name; }))
      throw DatasetError(where(file, r) + ": key 'robots': '" + name + "' is listed twice");
    const fs::path dir = fs::path(root) / name;
    if (!fs::is_directory(dir))
      throw DatasetError(where(file, r) + ": key 'robots': no folder " + dir.string());
    layout.robots.push_back({name, dir.string(), 0});
  }
  if (const YAML::Node offsets = y["clock_offset_ns"]) {
    if (!offsets.IsMap())
      throw DatasetError(where(file, offsets) + ": key 'clock_offset_ns': expected {robot: ns, ...}");
    for (const auto& kv : offsets) {
      const std::string name = kv.first.Scalar();
      const auto r = std::find_if(layout.robots.begin(), layout.robots.end(),
                                  [&](const TeamRobot& t) { return t.name == name; });
      if (r == layout.robots.end())
        throw DatasetError(where(file, kv.first) + ": key 'clock_offset_ns': '" + name +
                           "' is not in robots");
      try {
        r->clock_offset_ns = kv.second.as<TimeNs>();
      } catch (const YAML::Exception&) {
        throw DatasetError(where(file, kv.second) + ": key 'clock_offset_ns." + name +
                           "': expected an integer [ns], got '" + kv.second.Scalar() + "'");
      }
    }
  }
  return layout;
}

void write_team_yaml(const std::string& root, const std::vector<TeamRobot>& robots,
                     const std::string& comment) {
  std::error_code ec;
  fs::create_directories(root, ec);
  const fs::path file = fs::path(root) / kTeamFile;
  std::ofstream out(file);
  if (!comment.empty()) out << "# " << comment << "\n";
  out << "robots: [";
  for (std::size_t i = 0; i < robots.size(); ++i) out << (i ? ", " : "") << robots[i].name;
  out << "]\n";
  bool any = false;
  for (const TeamRobot& r : robots) {
    if (r.clock_offset_ns == 0) continue;
    out << (any ? ", " : "clock_offset_ns: {") << r.name << ": " << r.clock_offset_ns;
    any = true;
  }
  if (any) out << "}  # robot clock - team clock [ns]\n";
  if (!out) throw DatasetError("cannot write " + file.string());
}

}  // namespace msl::dataset
