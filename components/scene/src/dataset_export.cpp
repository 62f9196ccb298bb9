#include "msl/scene/dataset_export.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "msl/scene/renderer.hpp"

namespace msl::scene {

namespace fs = std::filesystem;

namespace {

std::ofstream open_out(const fs::path& p) {
  std::ofstream out(p);
  if (!out) throw std::runtime_error("cannot write " + p.string());
  out << std::setprecision(10);
  return out;
}

std::string matrix_yaml(const geometry::Pose3& pose) {
  const Eigen::Matrix3d r = pose.rotation.toRotationMatrix();
  std::ostringstream s;
  s << std::setprecision(12) << "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) s << r(i, j) << ", ";
    s << pose.translation(i) << ", ";
  }
  s << "0.0, 0.0, 0.0, 1.0]\n";
  return s.str();
}

}  // namespace

std::string camera_sensor_yaml(const SceneSimulator& sim) {
  const auto& c = sim.scenario().camera;
  const auto& k = c.intrinsics;
  const auto& d = c.distortion;
  std::ostringstream s;
  s << std::setprecision(12) << "%YAML:1.0\n"
    << "sensor_type: camera\ncomment: synthetic scenario " << sim.scenario().name << "\n"
    << "rate_hz: " << c.rate_hz << "\nresolution: [" << k.width_px << ", " << k.height_px << "]\n"
    << "camera_model: pinhole\nintrinsics: [" << k.fx_px << ", " << k.fy_px << ", " << k.cx_px << ", "
    << k.cy_px << "]\ndistortion_model: radial-tangential\ndistortion_coefficients: [" << d.k1 << ", " << d.k2
    << ", " << d.p1 << ", " << d.p2 << "]\n"
    << matrix_yaml(sim.kicker_camera_pose());
  return s.str();
}

ExportSummary export_dataset(const SceneSimulator& sim, const std::string& out_dir, double duration_s,
                             TimeNs time_zero_ns) {
  const Scenario& sc = sim.scenario();
  if (duration_s <= 0) duration_s = sc.duration_s;
  const fs::path root(out_dir);
  for (const char* sub : {"cam0/data", "imu0", "joints0", "ball0", "robot0"})
    fs::create_directories(root / sub);
  ExportSummary summary;

  // Camera.
  {
    auto csv = open_out(root / "cam0/data.csv");
    csv << "#timestamp [ns],filename\n";
    const Renderer renderer(sim);
    const int frames = static_cast<int>(std::floor(duration_s * sc.camera.rate_hz + 1e-9));
    for (int k = 0; k < frames; ++k) {
      if (sim.frame_dropped(k)) continue;
      const RenderedFrame f = renderer.render_frame(k);
      const TimeNs stamp = time_zero_ns + sim.recorded_stamp(k);
      const std::string name = std::to_string(stamp) + ".png";
      if (!cv::imwrite((root / "cam0/data" / name).string(), f.bgr)) {
        throw std::runtime_error("cannot write " + (root / "cam0/data" / name).string());
      }
      csv << stamp << "," << name << "\n";
      ++summary.frames;
    }
    auto yaml = open_out(root / "cam0/sensor.yaml");
    yaml << camera_sensor_yaml(sim);
  }

  // IMU, joints and ground truth at the IMU rate.
  const ImuSpec& imu = sc.imu;
  const double dt = 1.0 / imu.rate_hz;
  std::mt19937_64 rng(sc.seed * 7919u + 17u);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero(), accel_bias = Eigen::Vector3d::Zero();
  auto imu_csv = open_out(root / "imu0/data.csv");
  imu_csv << "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
             "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  auto joints_csv = open_out(root / "joints0/data.csv");
  joints_csv << "#timestamp [ns],left_wheel [rad],right_wheel [rad],kicker [rad]\n";
  auto ball_csv = open_out(root / "ball0/data.csv");
  ball_csv << "#timestamp [ns],p_x [m],p_y [m],p_z [m],v_x [m s^-1],v_y [m s^-1],v_z [m s^-1]\n";
  auto robot_csv = open_out(root / "robot0/data.csv");
  robot_csv << "#timestamp [ns],x [m],y [m],theta [rad]\n";
  const auto samples = static_cast<std::size_t>(std::floor(duration_s * imu.rate_hz + 1e-9));
  for (std::size_t i = 0; i < samples; ++i) {
    const TimeNs t = from_seconds(static_cast<double>(i) * dt);
    const TimeNs stamp = time_zero_ns + t;
    const ImuTruth m = sim.imu(t);
    Eigen::Vector3d w = m.angular_velocity_radps + gyro_bias, a = m.specific_force_mps2 + accel_bias;
    for (int j = 0; j < 3; ++j) {
      w(j) += gauss(rng) * imu.gyroscope_noise_density / std::sqrt(dt);
      a(j) += gauss(rng) * imu.accelerometer_noise_density / std::sqrt(dt);
      gyro_bias(j) += gauss(rng) * imu.gyroscope_random_walk * std::sqrt(dt);
      accel_bias(j) += gauss(rng) * imu.accelerometer_random_walk * std::sqrt(dt);
    }
    imu_csv << stamp << "," << w.x() << "," << w.y() << "," << w.z() << "," << a.x() << "," << a.y() << ","
            << a.z() << "\n";
    const RobotTruth r = sim.robot(t);
    joints_csv << stamp << "," << r.left_wheel_rad << "," << r.right_wheel_rad << "," << r.kicker_rad << "\n";
    robot_csv << stamp << "," << r.pose.x_m << "," << r.pose.y_m << "," << r.pose.theta_rad << "\n";
    const BallState b = sim.ball(t);
    ball_csv << stamp << "," << b.position_m.x() << "," << b.position_m.y() << "," << b.position_m.z() << ","
             << b.velocity_mps.x() << "," << b.velocity_mps.y() << "," << b.velocity_mps.z() << "\n";
  }
  summary.imu_samples = summary.joint_samples = samples;
  {
    auto y = open_out(root / "imu0/sensor.yaml");
    y << "%YAML:1.0\nsensor_type: imu\nrate_hz: " << imu.rate_hz
      << "\ngyroscope_noise_density: " << imu.gyroscope_noise_density
      << "\ngyroscope_random_walk: " << imu.gyroscope_random_walk
      << "\naccelerometer_noise_density: " << imu.accelerometer_noise_density
      << "\naccelerometer_random_walk: " << imu.accelerometer_random_walk << "\n"
      << matrix_yaml(geometry::Pose3());
  }
  {
    auto y = open_out(root / "joints0/sensor.yaml");
    y << "%YAML:1.0\nsensor_type: joints\nwheel_radius: " << sc.robot.wheel_radius_m
      << "\nwheel_separation: " << sc.robot.wheel_separation_m
      << "\nencoder_ticks_per_rev: 0\nrate_hz: " << imu.rate_hz << "\n";
  }
  {
    auto y = open_out(root / "robot.yaml");
    y << "%YAML:1.0\nx: " << sc.robot.initial_pose.x_m << "\ny: " << sc.robot.initial_pose.y_m
      << "\ntheta: " << sc.robot.initial_pose.theta_rad << "\nscenario: " << sc.name << "\n";
  }
  return summary;
}

}  // namespace msl::scene
