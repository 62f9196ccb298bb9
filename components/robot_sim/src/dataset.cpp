#include "msl/robot_sim/dataset.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace msl::robot_sim {

namespace {
std::string where(const std::string& path, std::size_t line) {
  return path + ":" + std::to_string(line) + ": ";
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

template <class T>
void check_sorted(const std::vector<T>& v, const std::string& path) {
  for (std::size_t i = 1; i < v.size(); ++i)
    if (v[i].t <= v[i - 1].t)
      throw DatasetError(path + ": timestamps not strictly increasing at row " + std::to_string(i + 1));
}
}  // namespace

std::vector<std::vector<double>> read_numeric_csv(const std::string& path, std::size_t min_columns) {
  std::ifstream in(path);
  if (!in) throw DatasetError(path + ": cannot open");
  std::vector<std::vector<double>> rows;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const char* begin = cell.c_str();
      char* end = nullptr;
      errno = 0;
      // Timestamps are integers up to 2^63: parse them exactly, the rest as doubles.
      const double value =
          row.empty() ? static_cast<double>(std::strtoll(begin, &end, 10)) : std::strtod(begin, &end);
      while (end && (*end == ' ' || *end == '\t')) ++end;
      if (end == begin || (end && *end != '\0') || errno == ERANGE)
        throw DatasetError(where(path, number) + "not a number: '" + cell + "'");
      row.push_back(value);
    }
    if (row.size() < min_columns)
      throw DatasetError(where(path, number) + "expected at least " + std::to_string(min_columns) +
                         " columns");
    rows.push_back(std::move(row));
  }
  return rows;
}

namespace {
// The first column again as an exact integer (a double loses ns beyond 2^53).
std::vector<TimeNs> read_stamps(const std::string& path) {
  std::ifstream in(path);
  std::vector<TimeNs> stamps;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == '\r') continue;
    stamps.push_back(std::strtoll(line.c_str(), nullptr, 10));
  }
  return stamps;
}
}  // namespace

std::vector<JointReading> load_joints_csv(const std::string& path) {
  const auto rows = read_numeric_csv(path, 4);
  const auto stamps = read_stamps(path);
  std::vector<JointReading> out(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    out[i] = JointReading{stamps[i], rows[i][1], rows[i][2], rows[i][3]};
  check_sorted(out, path);
  return out;
}

std::vector<ImuReading> load_imu_csv(const std::string& path) {
  const auto rows = read_numeric_csv(path, 7);
  const auto stamps = read_stamps(path);
  std::vector<ImuReading> out(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    out[i].t = stamps[i];
    out[i].gyro_radps = Eigen::Vector3d(rows[i][1], rows[i][2], rows[i][3]);
    out[i].accel_mps2 = Eigen::Vector3d(rows[i][4], rows[i][5], rows[i][6]);
  }
  check_sorted(out, path);
  return out;
}

std::optional<TimeNs> first_timestamp(const std::string& path) {
  if (!exists(path)) return std::nullopt;
  const auto stamps = read_stamps(path);
  if (stamps.empty()) return std::nullopt;
  return stamps.front();
}

RobotDataset load_robot_dataset(const std::string& folder) {
  RobotDataset d;
  const std::string joints = folder + "/joints0/data.csv";
  const std::string imu = folder + "/imu0/data.csv";
  if (!exists(joints) && !exists(imu))
    throw DatasetError(folder + ": neither joints0/data.csv nor imu0/data.csv");
  if (exists(joints)) d.joints = load_joints_csv(joints);
  if (exists(imu)) d.imu = load_imu_csv(imu);
  if (const auto cam = first_timestamp(folder + "/cam0/data.csv")) {
    d.epoch = *cam;
  } else {
    TimeNs first = INT64_MAX;
    if (!d.joints.empty()) first = std::min(first, d.joints.front().t);
    if (!d.imu.empty()) first = std::min(first, d.imu.front().t);
    d.epoch = first == INT64_MAX ? 0 : first;
  }
  return d;
}

}  // namespace msl::robot_sim
