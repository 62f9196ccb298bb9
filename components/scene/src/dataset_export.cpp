#include "msl/scene/dataset_export.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "msl/dataset/dataset.hpp"
#include "msl/dataset/team.hpp"
#include "msl/scene/renderer.hpp"
#include "msl/scene/robot_of_scenario.hpp"

namespace msl::scene {

namespace fs = std::filesystem;

namespace {

std::ofstream open_out(const fs::path& p) {
  std::ofstream out(p);
  if (!out) throw std::runtime_error("cannot write " + p.string());
  out << std::setprecision(10);
  return out;
}

}  // namespace

ExportSummary export_dataset(const SceneSimulator& sim, const std::string& out_dir, double duration_s,
                             TimeNs time_zero_ns, bool ball_truth) {
  const Scenario& sc = sim.scenario();
  if (duration_s <= 0) duration_s = sc.duration_s;
  const fs::path root(out_dir);
  for (const char* sub : {"cam0/data", "imu0", "joints0", "robot0"}) fs::create_directories(root / sub);
  const int balls = ball_truth ? sim.ball_count() : 0;
  for (int i = 0; i < balls; ++i) fs::create_directories((root / dataset::ball_truth_file(i)).parent_path());
  ExportSummary summary;

  // Camera.
  {
    auto csv = open_out(root / dataset::kImages);
    csv << dataset::kImagesHeader << "\n";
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
      csv << dataset::image_line({stamp, name}) << "\n";
      ++summary.frames;
    }
  }

  // IMU, joints and ground truth at the IMU rate.
  const ImuSpec& imu = sc.imu;
  const double dt = 1.0 / imu.rate_hz;
  std::mt19937_64 rng(sc.seed * 7919u + 17u);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero(), accel_bias = Eigen::Vector3d::Zero();
  auto imu_csv = open_out(root / dataset::kImu);
  imu_csv << dataset::kImuHeader << "\n";
  auto joints_csv = open_out(root / dataset::kJoints);
  joints_csv << dataset::joints_header() << "\n";
  std::vector<std::ofstream> ball_csv;
  for (int i = 0; i < balls; ++i) {
    ball_csv.push_back(open_out(root / dataset::ball_truth_file(i)));
    ball_csv.back() << dataset::kBallTruthHeader << "\n";
  }
  auto robot_csv = open_out(root / dataset::kRobotTruth);
  robot_csv << dataset::kRobotTruthHeader << "\n";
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
    imu_csv << dataset::imu_line({stamp, w, a}) << "\n";
    const RobotTruth r = sim.robot(t);
    joints_csv << dataset::joint_line({stamp, r.left_wheel_rad, r.right_wheel_rad, r.kicker_rad}) << "\n";
    robot_csv << dataset::robot_line({stamp, r.pose.x_m, r.pose.y_m, r.pose.theta_rad}) << "\n";
    for (int j = 0; j < balls; ++j) {
      const BallState b = sim.ball(t, j);
      ball_csv[static_cast<std::size_t>(j)] << dataset::ball_line({stamp, b.position_m, b.velocity_mps})
                                            << "\n";
    }
  }
  summary.imu_samples = summary.joint_samples = samples;
  // The sensor files: the scenario's robot, its joint angles written exactly (no encoder ticks).
  try {
    robot_description::DatasetFileNotes notes;
    notes.comment = "synthetic scenario " + sc.name;
    notes.joints_rate_hz = sc.imu.rate_hz;  // joints are sampled with the IMU
    robot_description::write_dataset_description(robot_description(sc, 0), root.string(), notes);
  } catch (const robot_description::DescriptionError& e) {
    throw std::runtime_error(e.what());
  }
  return summary;
}

std::vector<ExportSummary> export_team_dataset(const std::vector<TeamExportRobot>& robots,
                                               const std::string& out_dir, double duration_s,
                                               TimeNs time_zero_ns) {
  if (robots.empty()) throw std::runtime_error("a team export needs at least one robot");
  const SceneSimulator& first = *robots.front().sim;
  if (duration_s <= 0) duration_s = first.scenario().duration_s;
  const double dt = 1.0 / first.scenario().imu.rate_hz;
  const auto samples = static_cast<std::size_t>(std::floor(duration_s * first.scenario().imu.rate_hz + 1e-9));
  // The truth is written once: every robot must see the same balls, on the same kicks.
  for (const TeamExportRobot& r : robots) {
    if (r.sim->ball_count() != first.ball_count())
      throw std::runtime_error("scenario " + r.sim->scenario().name + " flies " +
                               std::to_string(r.sim->ball_count()) + " balls, " + first.scenario().name +
                               " " + std::to_string(first.ball_count()) +
                               ": a team's robots must see the same balls (extends)");
    for (std::size_t i = 0; i < samples; ++i) {
      const TimeNs t = from_seconds(static_cast<double>(i) * dt);
      for (int j = 0; j < first.ball_count(); ++j) {
        if ((r.sim->ball(t, j).position_m - first.ball(t, j).position_m).norm() > 1e-9) {
          std::ostringstream what;
          what << "scenario " << r.sim->scenario().name << "'s ball " << j << " is not "
               << first.scenario().name << "'s at " << to_seconds(t)
               << " s: a team's robots must see the same balls (extends)";
          throw std::runtime_error(what.str());
        }
      }
    }
  }
  const fs::path root(out_dir);
  std::vector<dataset::TeamRobot> layout;
  std::vector<ExportSummary> out;
  for (const TeamExportRobot& r : robots) {
    out.push_back(export_dataset(*r.sim, (root / r.name).string(), duration_s,
                                 time_zero_ns + r.clock_offset_ns, false));
    layout.push_back({r.name, (root / r.name).string(), r.clock_offset_ns});
  }
  try {
    dataset::write_team_yaml(out_dir, layout, "team of synthetic scenarios (msl_scene_export --team)");
  } catch (const dataset::DatasetError& e) {
    throw std::runtime_error(e.what());
  }
  std::vector<std::ofstream> ball_csv;
  for (int j = 0; j < first.ball_count(); ++j) {
    fs::create_directories((root / dataset::ball_truth_file(j)).parent_path());
    ball_csv.push_back(open_out(root / dataset::ball_truth_file(j)));
    ball_csv.back() << dataset::kBallTruthHeader << "\n";
  }
  for (std::size_t i = 0; i < samples; ++i) {
    const TimeNs t = from_seconds(static_cast<double>(i) * dt);
    for (int j = 0; j < first.ball_count(); ++j) {
      const BallState b = first.ball(t, j);
      ball_csv[static_cast<std::size_t>(j)]
          << dataset::ball_line({time_zero_ns + t, b.position_m, b.velocity_mps}) << "\n";
    }
  }
  for (int j = 0; j < first.ball_count(); ++j)
    if (!ball_csv[static_cast<std::size_t>(j)].flush())
      throw std::runtime_error("cannot write " + (root / dataset::ball_truth_file(j)).string());
  return out;
}

}  // namespace msl::scene
