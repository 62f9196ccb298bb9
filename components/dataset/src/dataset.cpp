#include "msl/dataset/dataset.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace msl::dataset {

namespace fs = std::filesystem;

namespace {

std::string where(const std::string& path, std::size_t line) {
  return path + ":" + std::to_string(line) + ": ";
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\n')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && s[i] == ' ') ++i;
  return s.substr(i);
}

// cam0 of a dataset root, or the root when it is cam0 itself.
fs::path cam0_of(const std::string& root) {
  const fs::path dir(root);
  return is_file(dir / kImages) || !is_file(dir / "data.csv") ? dir / "cam0" : dir;
}

template <class Row>
void check_increasing(const std::vector<Row>& v, const std::string& path) {
  for (std::size_t i = 1; i < v.size(); ++i)
    if (v[i].stamp <= v[i - 1].stamp)
      throw DatasetError(path + ": timestamps not strictly increasing at row " + std::to_string(i + 1));
}

template <class Row>
void drop_repeated(std::vector<Row>* v) {
  std::vector<Row> out;
  for (const Row& r : *v)
    if (out.empty() || r.stamp > out.back().stamp) out.push_back(r);
  v->swap(out);
}

// The shortest text that reads back as the same double.
std::string g(double v) {
  char b[32];
  for (int digits : {10, 15, 17}) {
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}

}  // namespace

std::string joints_header(const std::vector<std::string>& names) {
  std::string h = "#timestamp [ns]";
  for (const auto& n : names) h += "," + n + " [rad]";
  return h;
}

std::vector<std::vector<double>> read_numeric_csv(const std::string& path, std::size_t min_columns,
                                                  std::vector<TimeNs>* stamps) {
  std::ifstream in(path);
  if (!in) throw DatasetError(path + ": cannot open");
  std::vector<std::vector<double>> rows;
  if (stamps) stamps->clear();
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
      const bool first = row.empty();
      const long long stamp = first ? std::strtoll(begin, &end, 10) : 0;
      const double value = first ? static_cast<double>(stamp) : std::strtod(begin, &end);
      while (end && (*end == ' ' || *end == '\t')) ++end;
      if (end == begin || (end && *end != '\0') || errno == ERANGE)
        throw DatasetError(where(path, number) + "not a number: '" + cell + "'");
      if (first && stamps) stamps->push_back(stamp);
      row.push_back(value);
    }
    if (row.size() < min_columns)
      throw DatasetError(where(path, number) + "expected at least " + std::to_string(min_columns) +
                         " columns");
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<ImageEntry> read_images(const std::string& root) {
  const fs::path csv = cam0_of(root) / "data.csv";
  std::ifstream in(csv);
  if (!in) throw DatasetError(csv.string() + ": cannot open");
  std::vector<ImageEntry> out;
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    if (comma == std::string::npos) throw DatasetError(where(csv.string(), n) + "expected stamp,filename");
    char* end = nullptr;
    errno = 0;
    const std::string stamp = trim(line.substr(0, comma));
    const long long t = std::strtoll(stamp.c_str(), &end, 10);
    if (stamp.empty() || *end != '\0' || errno == ERANGE)
      throw DatasetError(where(csv.string(), n) + "bad timestamp '" + stamp + "'");
    out.push_back({t, trim(line.substr(comma + 1))});
  }
  if (out.empty()) throw DatasetError(csv.string() + ": lists no images");
  return out;
}

std::string image_folder(const std::string& root) { return (cam0_of(root) / "data").string(); }

std::vector<JointRow> read_joints(const std::string& root) {
  const fs::path path = fs::path(root) / kJoints;
  if (!is_file(path)) return {};
  std::vector<TimeNs> stamps;
  const auto rows = read_numeric_csv(path.string(), 4, &stamps);
  std::vector<JointRow> out(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    out[i] = JointRow{stamps[i], rows[i][1], rows[i][2], rows[i][3]};
  check_increasing(out, path.string());
  return out;
}

std::vector<ImuRow> read_imu(const std::string& root) {
  const fs::path path = fs::path(root) / kImu;
  if (!is_file(path)) return {};
  std::vector<TimeNs> stamps;
  const auto rows = read_numeric_csv(path.string(), 7, &stamps);
  std::vector<ImuRow> out(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    out[i].stamp = stamps[i];
    out[i].gyro_radps = Eigen::Vector3d(rows[i][1], rows[i][2], rows[i][3]);
    out[i].accel_mps2 = Eigen::Vector3d(rows[i][4], rows[i][5], rows[i][6]);
  }
  check_increasing(out, path.string());
  return out;
}

std::string ball_truth_file(int index) { return "ball" + std::to_string(index) + "/data.csv"; }

int ball_truth_count(const std::string& root) {
  int n = 0;
  while (is_file(fs::path(root) / ball_truth_file(n))) ++n;
  return n;
}

std::vector<BallRow> read_ball_truth(const std::string& root, int ball) {
  const fs::path path = fs::path(root) / ball_truth_file(ball);
  if (!is_file(path)) return {};
  std::vector<TimeNs> stamps;
  const auto rows = read_numeric_csv(path.string(), 7, &stamps);
  std::vector<BallRow> out(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    out[i] = BallRow{stamps[i], {rows[i][1], rows[i][2], rows[i][3]}, {rows[i][4], rows[i][5], rows[i][6]}};
  drop_repeated(&out);
  return out;
}

std::vector<RobotRow> read_robot_truth(const std::string& root) {
  const fs::path path = fs::path(root) / kRobotTruth;
  if (!is_file(path)) return {};
  std::vector<TimeNs> stamps;
  const auto rows = read_numeric_csv(path.string(), 4, &stamps);
  std::vector<RobotRow> out(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    out[i] = RobotRow{stamps[i], rows[i][1], rows[i][2], rows[i][3]};
  drop_repeated(&out);
  return out;
}

std::optional<TimeNs> epoch(const std::string& root) {
  if (is_file(fs::path(root) / kImages)) {
    try {
      return read_images(root).front().stamp;
    } catch (const DatasetError&) {
      // no usable image list: fall back to the robot streams
    }
  }
  std::optional<TimeNs> first;
  const auto joints = read_joints(root);
  const auto imu = read_imu(root);
  if (!joints.empty()) first = joints.front().stamp;
  if (!imu.empty() && (!first || imu.front().stamp < *first)) first = imu.front().stamp;
  return first;
}

std::string image_line(const ImageEntry& e) { return std::to_string(e.stamp) + "," + e.file; }
std::string joint_line(const JointRow& r) {
  return std::to_string(r.stamp) + "," + g(r.left_wheel_rad) + "," + g(r.right_wheel_rad) + "," +
         g(r.kicker_rad);
}
std::string imu_line(const ImuRow& r) {
  return std::to_string(r.stamp) + "," + g(r.gyro_radps.x()) + "," + g(r.gyro_radps.y()) + "," +
         g(r.gyro_radps.z()) + "," + g(r.accel_mps2.x()) + "," + g(r.accel_mps2.y()) + "," +
         g(r.accel_mps2.z());
}
std::string ball_line(const BallRow& r) {
  return std::to_string(r.stamp) + "," + g(r.position_m.x()) + "," + g(r.position_m.y()) + "," +
         g(r.position_m.z()) + "," + g(r.velocity_mps.x()) + "," + g(r.velocity_mps.y()) + "," +
         g(r.velocity_mps.z());
}
std::string robot_line(const RobotRow& r) {
  return std::to_string(r.stamp) + "," + g(r.x_m) + "," + g(r.y_m) + "," + g(r.theta_rad);
}

}  // namespace msl::dataset
