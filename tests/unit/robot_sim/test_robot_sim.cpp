// robot_sim core tests: drive integration, encoder quantisation, sensor rates and noise statistics (seed 11),
// slip injection, dataset CSV playback, and agreement with the shared scene.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "msl/robot_sim/dataset.hpp"
#include "msl/robot_sim/drive.hpp"
#include "msl/robot_sim/scene_truth.hpp"
#include "msl/robot_sim/sensors.hpp"
#include "msl/scene/scene.hpp"

namespace msl::robot_sim {
namespace {

TEST(Drive, StraightThenArcKinematics) {
  DriveProfile p;
  p.segments = {{2.0, 1.0, 0.0, 0.0}, {2.0, 1.0, 0.5, 0.2}};
  p.max_accel_mps2 = 1e6;  // instant
  p.max_yaw_accel_radps2 = 1e6;
  DriveSimulator d(p);
  const RobotTruth a = d.at(from_seconds(2.0));
  EXPECT_NEAR(a.pose.x_m, 2.0, 1e-3);
  EXPECT_NEAR(a.pose.y_m, 0.0, 1e-9);
  EXPECT_NEAR(a.left_wheel_rad, 2.0 / 0.05, 0.05);
  const RobotTruth b = d.at(from_seconds(4.0));
  EXPECT_NEAR(b.pose.theta_rad, 1.0, 1e-3);
  EXPECT_NEAR(b.kicker_rad, 0.4, 1e-3);
  // Arc of radius 2 m through 1 rad.
  EXPECT_NEAR(b.pose.x_m, 2.0 + 2.0 * std::sin(1.0), 2e-3);
  EXPECT_NEAR(b.pose.y_m, 2.0 * (1 - std::cos(1.0)), 2e-3);
  // Wheel angle difference = separation * heading / radius.
  EXPECT_NEAR(b.right_wheel_rad - b.left_wheel_rad, 0.4 * 1.0 / 0.05, 1e-2);
}

TEST(Sensors, QuantisationFloorsToTicks) {
  const double q = 2 * M_PI / 4096;
  EXPECT_DOUBLE_EQ(quantise(10.5 * q, 4096), 10 * q);
  EXPECT_DOUBLE_EQ(quantise(-0.5 * q, 4096), -q);
  EXPECT_DOUBLE_EQ(quantise(0.123, 0), 0.123);
}

TEST(Sensors, RatesBiasAndNoise) {
  DriveProfile p;  // standing still
  SensorParams s;
  s.seed = 11;
  s.gyro_bias_radps = Eigen::Vector3d(0.001, -0.002, 0.01);
  SensorSimulator sim(p, s);
  SensorBatch b;
  sim.advance_to(from_seconds(10.0), &b);
  EXPECT_EQ(b.joints.size(), 1001u);  // t = 0 .. 10 s inclusive
  EXPECT_EQ(b.imu.size(), 2001u);
  EXPECT_EQ(b.imu[1].t, 5'000'000);
  double mean = 0, var = 0, az = 0;
  for (const auto& m : b.imu) mean += m.gyro_radps.z(), az += m.accel_mps2.z();
  mean /= b.imu.size();
  for (const auto& m : b.imu) var += std::pow(m.gyro_radps.z() - mean, 2);
  const double sigma = std::sqrt(var / (b.imu.size() - 1));
  const double expected = 1.7e-4 * std::sqrt(200.0);
  std::printf("gyro z mean %.6f (bias 0.01), sigma %.6f (expected %.6f)\n", mean, sigma, expected);
  EXPECT_NEAR(mean, 0.01, 4 * expected / std::sqrt(2001.0));
  EXPECT_NEAR(sigma, expected, 0.05 * expected);
  EXPECT_NEAR(az / b.imu.size(), 9.81, 1e-3);
}

TEST(Sensors, SlipAddsWheelAngleOnOneWheel) {
  DriveProfile p;
  SensorParams s;
  s.encoder_ticks_per_rev = 0;
  s.slips = {{1.0, 0.5, false, 4.0}};
  SensorSimulator sim(p, s);
  SensorBatch b;
  sim.advance_to(from_seconds(3.0), &b);
  EXPECT_NEAR(b.joints.back().right_wheel_rad, 2.0, 1e-9);
  EXPECT_NEAR(b.joints.back().left_wheel_rad, 0.0, 1e-12);
}

TEST(Dataset, ReadsJointsAndImuCsv) {
  const auto dir = std::filesystem::temp_directory_path() / "msl_robot_sim_dataset_test";
  std::filesystem::create_directories(dir / "joints0");
  std::filesystem::create_directories(dir / "imu0");
  std::filesystem::create_directories(dir / "cam0");
  std::ofstream(dir / "joints0/data.csv")
      << "#timestamp [ns],left_wheel [rad],right_wheel [rad],kicker [rad]\r\n"
      << "1700000000000000001,0.1,0.2,0.3,99\r\n"
      << "1700000000010000001,0.2,0.4,0.3\r\n";
  std::ofstream(dir / "imu0/data.csv") << "#timestamp [ns],wx,wy,wz,ax,ay,az\n"
                                       << "1700000000005000001,0,0,0.5,0.1,0,9.81\n";
  std::ofstream(dir / "cam0/data.csv") << "#timestamp [ns],filename\n1700000000000000000,a.png\n";
  const RobotDataset d = load_robot_dataset(dir.string());
  ASSERT_EQ(d.joints.size(), 2u);
  ASSERT_EQ(d.imu.size(), 1u);
  EXPECT_EQ(d.joints[0].t, 1700000000000000001LL);  // exact ns beyond 2^53
  EXPECT_DOUBLE_EQ(d.joints[1].right_wheel_rad, 0.4);
  EXPECT_DOUBLE_EQ(d.imu[0].gyro_radps.z(), 0.5);
  EXPECT_EQ(d.epoch, 1700000000000000000LL);
  std::ofstream(dir / "imu0/data.csv") << "#h\n1,0,0,x,0,0,0\n";
  EXPECT_THROW(load_robot_dataset(dir.string()), DatasetError);
  // A required stream missing or empty is named, never an empty robot.
  const auto error_of = [&] {
    try {
      load_robot_dataset(dir.string());
    } catch (const DatasetError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::filesystem::remove(dir / "imu0/data.csv");
  EXPECT_NE(error_of().find("imu0/data.csv missing or empty"), std::string::npos) << error_of();
  std::ofstream(dir / "imu0/data.csv") << "#timestamp [ns],wx,wy,wz,ax,ay,az\n";
  EXPECT_NE(error_of().find("imu0/data.csv missing or empty"), std::string::npos) << error_of();
  std::ofstream(dir / "imu0/data.csv") << "#timestamp [ns],wx,wy,wz,ax,ay,az\n1,0,0,0,0,0,9.8\n";
  std::filesystem::remove(dir / "joints0/data.csv");
  EXPECT_NE(error_of().find("joints0/data.csv missing or empty"), std::string::npos) << error_of();
  std::filesystem::remove_all(dir);
}

// GIVEN the scenario the camera renders
// THEN robot_sim's noise-free continuous encoders and gyro reproduce the scene's truth on the same timeline.
TEST(SceneTruth, SensorsFollowTheScene) {
  const auto scene = std::make_shared<const scene::SceneSimulator>(
      scene::load_scenario(std::string(MSL_SOURCE_DIR) + "/config/scenarios/moving_lob.yaml"));
  SensorParams s = sensor_params_from(scene->scenario(), 0);
  s.gyro_noise_density = 0.0;
  s.gyro_bias_random_walk = 0.0;
  SensorSimulator sim(scene_truth(scene), s);
  SensorBatch b;
  sim.advance_to(from_seconds(2.0), &b);
  ASSERT_EQ(b.joints.size(), 201u);
  for (const auto& j : b.joints) {
    const scene::RobotTruth t = scene->robot(j.t);
    EXPECT_DOUBLE_EQ(j.left_wheel_rad, t.left_wheel_rad);
    EXPECT_DOUBLE_EQ(j.kicker_rad, t.kicker_rad);
  }
  for (const auto& m : b.imu) EXPECT_NEAR(m.gyro_radps.z(), scene->robot(m.t).omega_radps, 1e-12);
}

}  // namespace
}  // namespace msl::robot_sim
