// The robot description: the shipped default robot, YAML round trip, errors with file:line, the DATASET.md
// sensor files both ways (a foreign dataset's own robot), and a scenario's robot.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "msl/robot_description/robot_description.hpp"
#include "msl/scene/robot_of_scenario.hpp"

namespace rd = msl::robot_description;
namespace fs = std::filesystem;

namespace {

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string error_of(const std::string& path) {
  try {
    rd::load_robot_description(path);
  } catch (const rd::DescriptionError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RobotDescription, TheShippedDefaultRobotIsTheInCodeDefault) {
  const rd::RobotDescription shipped =
      rd::load_robot_description(std::string(MSL_SOURCE_DIR) + "/config/robots/default.yaml");
  const rd::RobotDescription code;
  EXPECT_EQ(shipped.name, "default");
  EXPECT_DOUBLE_EQ(shipped.wheels.radius_m, code.wheels.radius_m);
  EXPECT_EQ(shipped.wheels.encoder_ticks_per_rev, code.wheels.encoder_ticks_per_rev);
  EXPECT_DOUBLE_EQ(shipped.imu.gyroscope_noise_density, code.imu.gyroscope_noise_density);
  EXPECT_DOUBLE_EQ(shipped.imu.accelerometer_random_walk, code.imu.accelerometer_random_walk);
  for (int i = 0; i < 16; ++i)
    EXPECT_NEAR(shipped.camera.T_kicker_camera[i], code.camera.T_kicker_camera[i], 1e-11);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(shipped.camera.intrinsics[i], code.camera.intrinsics[i]);
  EXPECT_FALSE(shipped.start);  // a robot, not a placement
}

TEST(RobotDescription, ScenariosTakeTheirRobotFromItAndMayNotRepeatIt) {
  // GIVEN keeper_lob, which names config/robots/goalkeeper.yaml
  const std::string dir = std::string(MSL_SOURCE_DIR) + "/config";
  const auto scenario = msl::scene::load_scenario(dir + "/scenarios/keeper_lob.yaml");
  const rd::RobotDescription goalkeeper = rd::load_robot_description(dir + "/robots/goalkeeper.yaml");
  // THEN the simulated robot is that description (what sim.yaml hands to the nav fuser), placed by the
  // scenario
  const rd::RobotDescription sim = msl::scene::robot_description(scenario);
  for (int i = 0; i < 16; ++i)
    EXPECT_NEAR(sim.camera.T_kicker_camera[i], goalkeeper.camera.T_kicker_camera[i], 1e-12);
  EXPECT_DOUBLE_EQ(sim.camera.intrinsics[0], goalkeeper.camera.intrinsics[0]);
  EXPECT_DOUBLE_EQ(sim.camera.distortion[1], goalkeeper.camera.distortion[1]);
  EXPECT_DOUBLE_EQ(sim.wheels.separation_m, goalkeeper.wheels.separation_m);
  EXPECT_DOUBLE_EQ(sim.ball.radius_m, goalkeeper.ball.radius_m);
  ASSERT_TRUE(sim.start);
  EXPECT_DOUBLE_EQ(sim.start->x_m, -10.2);
  // ... and a scenario that repeats a robot key is refused, naming the line and the description.
  const std::string bad =
      write("msl_robot_repeats.yaml",
            "name: x\nrobot_description: " + dir + "/robots/goalkeeper.yaml\ncamera:\n  pitch_deg: 15\n");
  try {
    msl::scene::load_scenario(bad);
    ADD_FAILURE() << "accepted a repeated camera mount";
  } catch (const msl::scene::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":4: key 'camera.pitch_deg': given by the robot description"),
              std::string::npos)
        << e.what();
  }
}

TEST(RobotDescription, YamlRoundTripKeepsEveryValue) {
  rd::RobotDescription r = msl::scene::robot_description(
      msl::scene::load_scenario(std::string(MSL_SOURCE_DIR) + "/config/scenarios/turning_keeper.yaml"));
  r.joints.kicker = "upper_body";
  const rd::RobotDescription back =
      rd::load_robot_description(write("msl_robot_roundtrip.yaml", rd::to_yaml(r)));
  EXPECT_EQ(back.name, "turning_keeper");
  EXPECT_EQ(back.joints.kicker, "upper_body");
  ASSERT_TRUE(back.start);
  EXPECT_NEAR(back.start->theta_rad, r.start->theta_rad, 1e-12);
  for (int i = 0; i < 16; ++i)
    EXPECT_NEAR(back.camera.T_kicker_camera[i], r.camera.T_kicker_camera[i], 1e-11);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(back.camera.distortion[i], r.camera.distortion[i]);
}

TEST(RobotDescription, BadFilesNameFileLineAndKey) {
  const std::string typo = write("msl_robot_typo.yaml", "name: r\nwheels:\n  radius: 0.05\n");
  EXPECT_NE(error_of(typo).find(typo + ":3: robot: key 'wheels.radius': unknown key"), std::string::npos)
      << error_of(typo);
  const std::string skew = write(
      "msl_robot_skew.yaml", "camera: {T_kicker_camera: [1, 1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}\n");
  EXPECT_NE(error_of(skew).find("key 'camera.T_kicker_camera': the 3x3 part is not a rotation"),
            std::string::npos);
  const std::string half = write("msl_robot_half_start.yaml", "start: {x_m: 1}\n");
  EXPECT_NE(error_of(half).find("key 'start'"), std::string::npos);
  EXPECT_NE(error_of("/nonexistent/robot.yaml").find("no such robot description"), std::string::npos);
}

// Found by fuzz_dataset: a sensor.yaml that is one scalar threw YAML::BadSubscript past the reader.
TEST(RobotDescription, MalformedCameraSensorYamlNamesTheFile) {
  const auto error_of = [](const std::string& path) -> std::string {
    try {
      rd::read_camera_sensor_yaml(path);
    } catch (const rd::DescriptionError& e) {
      return e.what();
    }
    return "";
  };
  const std::string scalar = write("msl_cam_scalar.yaml", "just text\n");
  EXPECT_NE(error_of(scalar).find(scalar + ":1: expected 'key: value' lines"), std::string::npos)
      << error_of(scalar);
  const std::string list = write("msl_cam_list.yaml", "- 1\n- 2\n");
  EXPECT_NE(error_of(list).find("found a list"), std::string::npos) << error_of(list);
  const std::string half =
      write("msl_cam_half_pixel.yaml", "resolution: [640.5, 480]\nintrinsics: [500, 500, 320, 240]\n");
  EXPECT_NE(error_of(half).find("key 'resolution': needs two whole numbers"), std::string::npos)
      << error_of(half);
  const std::string nan =
      write("msl_cam_nan.yaml", "resolution: [640, 480]\nintrinsics: [.nan, 500, 320, 240]\n");
  EXPECT_NE(error_of(nan).find("key 'intrinsics': fx, fy must be > 0"), std::string::npos) << error_of(nan);
  const std::string inf = write("msl_cam_inf_k1.yaml",
                                "resolution: [640, 480]\nintrinsics: [500, 500, 320, 240]\n"
                                "distortion_coefficients: [.inf, 0, 0, 0]\n");
  EXPECT_NE(error_of(inf).find("key 'distortion_coefficients': not finite"), std::string::npos)
      << error_of(inf);
}

TEST(RobotDescription, ForeignDatasetSensorFiles) {
  const std::string root = std::string(MSL_SOURCE_DIR) + "/../shared/datasets/keeper_lob_s101";
  if (!fs::exists(root + "/cam0/sensor.yaml")) GTEST_SKIP() << "no " << root;
  const rd::RobotDescription r = rd::load_robot_description(root);
  EXPECT_DOUBLE_EQ(r.wheels.radius_m, 0.0625);  // not our simulator's 0.05
  EXPECT_DOUBLE_EQ(r.camera.intrinsics[0], 560.0);
  EXPECT_DOUBLE_EQ(r.camera.distortion[0], -0.12);
  EXPECT_DOUBLE_EQ(r.camera.T_kicker_camera[11], 0.45);
  EXPECT_DOUBLE_EQ(r.imu.gyroscope_noise_density, 0.005);
  ASSERT_TRUE(r.start);
  EXPECT_DOUBLE_EQ(r.start->x_m, -10.3);
}

TEST(RobotDescription, DatasetWriteThenReadIsTheSameRobot) {
  rd::RobotDescription r;
  r.wheels.radius_m = 0.07;
  r.imu.gyroscope_noise_density = 3e-4;
  r.camera.intrinsics = {600, 601, 330, 250};
  r.start = rd::StartPose{-9.0, 1.0, 0.5};
  const fs::path dir = fs::temp_directory_path() / "msl_robot_dataset";
  fs::remove_all(dir);
  rd::DatasetFileNotes notes;
  notes.cam0 = {"where the intrinsics came from"};
  notes.accelerometer_random_walk_known = false;
  rd::write_dataset_description(r, dir.string(), notes);
  const rd::RobotDescription back = rd::read_dataset_description(dir.string());
  const rd::DatasetSensors sensors = rd::read_dataset_sensors(dir.string());
  EXPECT_FALSE(sensors.accelerometer_random_walk);  // left out, not written as a default
  EXPECT_TRUE(sensors.accelerometer_noise_density);
  std::ifstream cam(dir / "cam0/sensor.yaml");
  std::string first, second;
  std::getline(cam, first);
  std::getline(cam, second);
  EXPECT_EQ(first, "%YAML:1.0");
  EXPECT_EQ(second, "# where the intrinsics came from");
  EXPECT_DOUBLE_EQ(back.wheels.radius_m, 0.07);
  EXPECT_DOUBLE_EQ(back.imu.gyroscope_noise_density, 3e-4);
  EXPECT_DOUBLE_EQ(back.camera.intrinsics[1], 601);
  ASSERT_TRUE(back.start);
  EXPECT_DOUBLE_EQ(back.start->theta_rad, 0.5);
  for (int i = 0; i < 16; ++i)
    EXPECT_NEAR(back.camera.T_kicker_camera[i], r.camera.T_kicker_camera[i], 1e-11);
}
