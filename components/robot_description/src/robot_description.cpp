#include "msl/robot_description/robot_description.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>

#include "msl/common/params.hpp"

namespace msl::robot_description {

namespace fs = std::filesystem;

namespace {

// The robot YAML form, declared once: loading (with file:line errors) and writing use the same keys.
struct Form {
  RobotDescription r;
  double ticks = 0;
  double start_x = std::nan(""), start_y = std::nan(""), start_theta = std::nan("");
  std::vector<double> intrinsics, distortion, mount;
  params::ParameterSet set{"robot"};

  Form() {
    ticks = r.wheels.encoder_ticks_per_rev;
    intrinsics.assign(r.camera.intrinsics.begin(), r.camera.intrinsics.end());
    distortion.assign(r.camera.distortion.begin(), r.camera.distortion.end());
    mount.assign(r.camera.T_kicker_camera.begin(), r.camera.T_kicker_camera.end());
    set.declare("name", &r.name, "robot name");
    set.declare("wheels.radius_m", &r.wheels.radius_m, "wheel radius [m]").range(0.005, 1.0);
    set.declare("wheels.separation_m", &r.wheels.separation_m, "distance between the wheels [m]")
        .range(0.05, 3.0);
    set.declare("wheels.encoder_ticks_per_rev", &ticks, "encoder resolution; 0 = continuous").range(0, 1e7);
    set.declare("imu.rate_hz", &r.imu.rate_hz, "IMU rate [Hz]").range(1, 10000);
    set.declare("imu.gyroscope_noise_density", &r.imu.gyroscope_noise_density, "[rad/s/sqrt(Hz)]")
        .range(0, 1);
    set.declare("imu.gyroscope_random_walk", &r.imu.gyroscope_random_walk, "[rad/s^2/sqrt(Hz)]").range(0, 1);
    set.declare("imu.accelerometer_noise_density", &r.imu.accelerometer_noise_density, "[m/s^2/sqrt(Hz)]")
        .range(0, 10);
    set.declare("imu.accelerometer_random_walk", &r.imu.accelerometer_random_walk, "[m/s^3/sqrt(Hz)]")
        .range(0, 10);
    set.declare("joints.left_wheel", &r.joints.left_wheel, "JointState name of the left wheel");
    set.declare("joints.right_wheel", &r.joints.right_wheel, "JointState name of the right wheel");
    set.declare("joints.kicker", &r.joints.kicker,
                "JointState name of the kicker (camera carrier) yaw joint");
    set.declare("camera.width_px", &r.camera.width_px, "image width [px]").range(16, 8192);
    set.declare("camera.height_px", &r.camera.height_px, "image height [px]").range(16, 8192);
    set.declare("camera.rate_hz", &r.camera.rate_hz, "frame rate [Hz]").range(1, 1000);
    set.declare("camera.intrinsics", &intrinsics, "fx fy cx cy [px]").size(4);
    set.declare("camera.distortion", &distortion, "k1 k2 p1 p2 k3 (plumb_bob)").size(5);
    set.declare("camera.T_kicker_camera", &mount, "optical frame -> kicker, row-major 4x4 (EuRoC T_BS)")
        .size(16);
    set.declare("ball.radius_m", &r.ball.radius_m, "ball radius [m]").range(0.05, 0.2);
    set.declare("ball.mass_kg", &r.ball.mass_kg, "ball mass [kg]").range(0.1, 1.0);
    set.declare("start.x_m", &start_x, "where it starts in the world (a scenario or dataset) [m]")
        .range(-100, 100);
    set.declare("start.y_m", &start_y, "[m]").range(-100, 100);
    set.declare("start.theta_rad", &start_theta, "[rad]").range(-10, 10);
  }

  RobotDescription finish(const std::string& source) {
    r.wheels.encoder_ticks_per_rev = static_cast<std::uint32_t>(ticks);
    std::copy(intrinsics.begin(), intrinsics.end(), r.camera.intrinsics.begin());
    std::copy(distortion.begin(), distortion.end(), r.camera.distortion.begin());
    std::copy(mount.begin(), mount.end(), r.camera.T_kicker_camera.begin());
    const int given = std::isfinite(start_x) + std::isfinite(start_y) + std::isfinite(start_theta);
    if (given == 3) r.start = StartPose{start_x, start_y, start_theta};
    if (given != 0 && given != 3)
      throw DescriptionError(source + ": key 'start': give all of x_m, y_m and theta_rad, or none");
    const auto& m = r.camera.T_kicker_camera;
    if (m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0)
      throw DescriptionError(source + ": key 'camera.T_kicker_camera': last row must be 0 0 0 1");
    for (int i = 0; i < 3; ++i) {  // a rotation: orthonormal rows
      for (int j = 0; j < 3; ++j) {
        double dot = 0;
        for (int k = 0; k < 3; ++k) dot += m[i * 4 + k] * m[j * 4 + k];
        if (std::abs(dot - (i == j ? 1.0 : 0.0)) > 1e-6)
          throw DescriptionError(source + ": key 'camera.T_kicker_camera': the 3x3 part is not a rotation");
      }
    }
    return r;
  }
};

std::optional<YAML::Node> load_sensor_yaml(const fs::path& path, bool required) {
  std::ifstream in(path);
  if (!in) {
    if (required) throw DescriptionError(path.string() + ": cannot open");
    return std::nullopt;
  }
  std::stringstream ss;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("%YAML", 0) == 0) continue;  // OpenCV's header, not YAML 1.2
    ss << line << "\n";
  }
  try {
    return YAML::Load(ss.str());
  } catch (const YAML::Exception& e) {
    throw DescriptionError(path.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

template <typename T>
std::optional<T> get(const YAML::Node& y, const char* key, const fs::path& file) {
  if (!y.IsDefined() || y.IsNull()) return std::nullopt;
  if (!y.IsMap()) {
    throw DescriptionError(
        file.string() + ":" + std::to_string(y.Mark().line + 1) + ": expected 'key: value' lines, found " +
        (y.IsSequence() ? "a list" : "'" + y.Scalar() + "'") + " (looking for '" + key + "')");
  }
  if (!y[key]) return std::nullopt;
  try {
    return y[key].as<T>();
  } catch (const YAML::Exception& e) {
    throw DescriptionError(file.string() + ":" + std::to_string(y[key].Mark().line + 1) + ": key '" + key +
                           "': " + e.msg);
  }
}

template <std::size_t N>
void get_array(const YAML::Node& y, const char* key, const fs::path& file, std::array<double, N>* out,
               std::size_t min_size) {
  const auto v = get<std::vector<double>>(y, key, file);
  if (!v) return;
  if (v->size() < min_size || v->size() > N)
    throw DescriptionError(file.string() + ":" + std::to_string(y[key].Mark().line + 1) + ": key '" + key +
                           "': expected " + std::to_string(min_size) + " to " + std::to_string(N) +
                           " numbers");
  out->fill(0.0);
  std::copy(v->begin(), v->end(), out->begin());
}

std::ofstream open_out(const fs::path& p) {
  std::ofstream out(p);
  if (!out) throw DescriptionError("cannot write " + p.string());
  out << std::setprecision(15);
  return out;
}

template <class C>
std::string list(const C& values) {
  std::ostringstream s;
  s << std::setprecision(15) << "[";
  for (std::size_t i = 0; i < values.size(); ++i) s << (i ? ", " : "") << values[i];
  s << "]";
  return s.str();
}

}  // namespace

RobotDescription load_robot_description(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return read_dataset_description(path);
  if (!fs::is_regular_file(path, ec))
    throw DescriptionError(path + ": no such robot description file or dataset folder");
  Form form;
  try {
    form.set.load_file(path);
  } catch (const params::ParameterError& e) {
    throw DescriptionError(e.what());
  }
  return form.finish(path);
}

std::string to_yaml(const RobotDescription& r) {
  std::ostringstream s;
  s << std::setprecision(15) << "name: " << r.name << "\n"
    << "wheels: {radius_m: " << r.wheels.radius_m << ", separation_m: " << r.wheels.separation_m
    << ", encoder_ticks_per_rev: " << r.wheels.encoder_ticks_per_rev << "}\n"
    << "imu: {rate_hz: " << r.imu.rate_hz << ", gyroscope_noise_density: " << r.imu.gyroscope_noise_density
    << ", gyroscope_random_walk: " << r.imu.gyroscope_random_walk
    << ", accelerometer_noise_density: " << r.imu.accelerometer_noise_density
    << ", accelerometer_random_walk: " << r.imu.accelerometer_random_walk << "}\n"
    << "joints: {left_wheel: " << r.joints.left_wheel << ", right_wheel: " << r.joints.right_wheel
    << ", kicker: " << r.joints.kicker << "}\n"
    << "camera:\n  width_px: " << r.camera.width_px << "\n  height_px: " << r.camera.height_px
    << "\n  rate_hz: " << r.camera.rate_hz << "\n  intrinsics: " << list(r.camera.intrinsics)
    << "\n  distortion: " << list(r.camera.distortion)
    << "\n  T_kicker_camera: " << list(r.camera.T_kicker_camera) << "\nball: {radius_m: " << r.ball.radius_m
    << ", mass_kg: " << r.ball.mass_kg << "}\n";
  if (r.start)
    s << "start: {x_m: " << r.start->x_m << ", y_m: " << r.start->y_m << ", theta_rad: " << r.start->theta_rad
      << "}\n";
  return s.str();
}

Camera read_camera_sensor_yaml(const std::string& path, bool* has_mount) {
  const fs::path cam_yaml(path);
  const YAML::Node cam = *load_sensor_yaml(cam_yaml, true);
  Camera c;
  if (auto v = get<double>(cam, "rate_hz", cam_yaml)) c.rate_hz = *v;
  std::array<double, 2> resolution{static_cast<double>(c.width_px), static_cast<double>(c.height_px)};
  get_array(cam, "resolution", cam_yaml, &resolution, 2);
  for (const double side : resolution) {
    if (!(side >= 1 && side <= 16384) || side != std::floor(side))
      throw DescriptionError(cam_yaml.string() +
                             ": key 'resolution': needs two whole numbers of pixels in 1..16384");
  }
  c.width_px = static_cast<int>(resolution[0]);
  c.height_px = static_cast<int>(resolution[1]);
  if (!cam["intrinsics"])
    throw DescriptionError(cam_yaml.string() + ": key 'intrinsics': required (fx fy cx cy)");
  get_array(cam, "intrinsics", cam_yaml, &c.intrinsics, 4);
  if (!(c.intrinsics[0] > 0 && c.intrinsics[1] > 0) ||
      !std::isfinite(c.intrinsics[0] + c.intrinsics[1] + c.intrinsics[2] + c.intrinsics[3]))
    throw DescriptionError(cam_yaml.string() + ": key 'intrinsics': fx, fy must be > 0 and all four finite");
  if (cam["distortion_coefficients"]) get_array(cam, "distortion_coefficients", cam_yaml, &c.distortion, 4);
  for (const double k : c.distortion) {
    if (!std::isfinite(k))
      throw DescriptionError(cam_yaml.string() + ": key 'distortion_coefficients': not finite");
  }
  if (has_mount) *has_mount = static_cast<bool>(cam["T_BS"]);
  if (cam["T_BS"]) {
    const auto data = get<std::vector<double>>(cam["T_BS"], "data", cam_yaml);
    if (!data || data->size() != 16)
      throw DescriptionError(cam_yaml.string() + ": key 'T_BS.data': needs 16 numbers");
    std::copy(data->begin(), data->end(), c.T_kicker_camera.begin());
  }
  return c;
}

DatasetSensors read_dataset_sensors(const std::string& root) {
  DatasetSensors s;
  const fs::path dir(root);
  s.camera = read_camera_sensor_yaml((dir / "cam0/sensor.yaml").string(), &s.has_mount);
  const fs::path joints_yaml = dir / "joints0/sensor.yaml";
  if (auto j = load_sensor_yaml(joints_yaml, false)) {
    s.wheel_radius_m = get<double>(*j, "wheel_radius", joints_yaml);
    s.wheel_separation_m = get<double>(*j, "wheel_separation", joints_yaml);
    s.encoder_ticks_per_rev = get<std::uint32_t>(*j, "encoder_ticks_per_rev", joints_yaml);
  }
  const fs::path imu_yaml = dir / "imu0/sensor.yaml";
  if (auto i = load_sensor_yaml(imu_yaml, false)) {
    s.imu_rate_hz = get<double>(*i, "rate_hz", imu_yaml);
    s.gyroscope_noise_density = get<double>(*i, "gyroscope_noise_density", imu_yaml);
    if (s.gyroscope_noise_density && !(*s.gyroscope_noise_density > 0)) s.gyroscope_noise_density.reset();
    s.gyroscope_random_walk = get<double>(*i, "gyroscope_random_walk", imu_yaml);
    s.accelerometer_noise_density = get<double>(*i, "accelerometer_noise_density", imu_yaml);
    s.accelerometer_random_walk = get<double>(*i, "accelerometer_random_walk", imu_yaml);
  }
  const fs::path robot_yaml = dir / "robot.yaml";
  if (auto y = load_sensor_yaml(robot_yaml, false)) {
    const auto x = get<double>(*y, "x", robot_yaml), yy = get<double>(*y, "y", robot_yaml),
               theta = get<double>(*y, "theta", robot_yaml);
    if (x && yy && theta) s.start = StartPose{*x, *yy, *theta};
    s.scenario = get<std::string>(*y, "scenario", robot_yaml);
  }
  return s;
}

RobotDescription read_dataset_description(const std::string& root) {
  const DatasetSensors s = read_dataset_sensors(root);
  RobotDescription r;
  const fs::path dir(root);
  r.name = s.scenario.value_or(dir.lexically_normal().filename().string());
  if (r.name.empty()) r.name = dir.lexically_normal().parent_path().filename().string();
  const std::array<double, 16> mount = r.camera.T_kicker_camera;
  r.camera = s.camera;
  if (!s.has_mount) r.camera.T_kicker_camera = mount;
  r.wheels.radius_m = s.wheel_radius_m.value_or(r.wheels.radius_m);
  r.wheels.separation_m = s.wheel_separation_m.value_or(r.wheels.separation_m);
  r.wheels.encoder_ticks_per_rev = s.encoder_ticks_per_rev.value_or(r.wheels.encoder_ticks_per_rev);
  r.imu.rate_hz = s.imu_rate_hz.value_or(r.imu.rate_hz);
  r.imu.gyroscope_noise_density = s.gyroscope_noise_density.value_or(r.imu.gyroscope_noise_density);
  r.imu.gyroscope_random_walk = s.gyroscope_random_walk.value_or(r.imu.gyroscope_random_walk);
  r.imu.accelerometer_noise_density =
      s.accelerometer_noise_density.value_or(r.imu.accelerometer_noise_density);
  r.imu.accelerometer_random_walk = s.accelerometer_random_walk.value_or(r.imu.accelerometer_random_walk);
  r.start = s.start;
  return r;
}

void write_dataset_description(const RobotDescription& r, const std::string& root,
                               const DatasetFileNotes& n) {
  const fs::path dir(root);
  std::error_code ec;
  for (const char* sub : {"cam0", "joints0", "imu0"}) fs::create_directories(dir / sub, ec);
  const auto head = [](std::ostream& y, const std::vector<std::string>& lines) {
    y << "%YAML:1.0\n";
    for (const auto& l : lines) y << "# " << l << "\n";
  };
  const std::string comment = n.comment.empty() ? "" : "comment: \"" + n.comment + "\"\n";
  {
    auto y = open_out(dir / "cam0/sensor.yaml");
    const auto& c = r.camera;
    std::vector<double> d(c.distortion.begin(), c.distortion.end());
    if (d[4] == 0.0) d.resize(4);
    head(y, n.cam0);
    y << "sensor_type: camera\n"
      << comment << "rate_hz: " << c.rate_hz << "\nresolution: [" << c.width_px << ", " << c.height_px
      << "]\ncamera_model: pinhole\nintrinsics: " << list(c.intrinsics)
      << "\ndistortion_model: radial-tangential\ndistortion_coefficients: " << list(d)
      << "\nT_BS:\n  cols: 4\n  rows: 4\n  data: " << list(c.T_kicker_camera) << "\n";
  }
  {
    auto y = open_out(dir / "joints0/sensor.yaml");
    head(y, n.joints0);
    y << "sensor_type: joints\n"
      << comment << "wheel_radius: " << r.wheels.radius_m << "\nwheel_separation: " << r.wheels.separation_m
      << "\nencoder_ticks_per_rev: " << r.wheels.encoder_ticks_per_rev << "\n";
    if (n.joints_rate_hz) y << "rate_hz: " << *n.joints_rate_hz << "\n";
  }
  {
    auto y = open_out(dir / "imu0/sensor.yaml");
    head(y, n.imu0);
    y << "sensor_type: imu\n"
      << comment << "rate_hz: " << r.imu.rate_hz
      << "\ngyroscope_noise_density: " << r.imu.gyroscope_noise_density
      << "\ngyroscope_random_walk: " << r.imu.gyroscope_random_walk << "\n";
    if (n.accelerometer_noise_known)
      y << "accelerometer_noise_density: " << r.imu.accelerometer_noise_density << "\n";
    if (n.accelerometer_random_walk_known)
      y << "accelerometer_random_walk: " << r.imu.accelerometer_random_walk << "\n";
    y << "T_BS:\n  cols: 4\n  rows: 4\n  data: " << list(n.T_base_imu) << "\n";
  }
  if (r.start) {
    auto y = open_out(dir / "robot.yaml");
    head(y, n.robot);
    y << "x: " << r.start->x_m << "\ny: " << r.start->y_m << "\ntheta: " << r.start->theta_rad << "\n";
    if (!r.name.empty()) y << "scenario: " << r.name << "\n";
  }
}

}  // namespace msl::robot_description
