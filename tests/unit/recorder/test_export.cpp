// msl-export: the track CSV of DATASET.md from BallTrackArray messages, and a dataset folder (cam0 PNGs,
// imu0 and joints0 CSVs) from Image, Imu and JointState messages, read back from a real MCAP file; the
// sensor.yaml files and robot.yaml from CameraInfo, /tf and a nav fuser config; a recording that lacks them
// is an error that names what is missing and leaves nothing behind. Messages are serialised with the
// generated types' CDR code, as a DDS writer would.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>
#include <msl_msgs/msg/BallTrackArray.h>
#include <sensor_msgs/msg/CameraInfo.h>
#include <sensor_msgs/msg/Image.h>
#include <sensor_msgs/msg/Imu.h>
#include <sensor_msgs/msg/JointState.h>
#include <tf2_msgs/msg/TFMessage.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "exporter.hpp"
#include "msl/dataset/track_csv.hpp"
#include "msl/recorder/recording.hpp"

namespace msl::recorder {
namespace {

template <class T>
std::vector<std::uint8_t> to_cdr(const T& msg) {
  std::vector<char> buf(T::getMaxCdrSerializedSize() + 4 + 4 * 921600);
  eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  msg.serialize(cdr);
  return std::vector<std::uint8_t>(buf.begin(),
                                   buf.begin() + static_cast<long>(cdr.getSerializedDataLength()));
}

builtin_interfaces::msg::Time stamp(std::int64_t ns) {
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<std::int32_t>(ns / 1'000'000'000));
  t.nanosec(static_cast<std::uint32_t>(ns % 1'000'000'000));
  return t;
}

std::vector<std::string> lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

class ExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("msl_export_test_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(ExportTest, TracksImagesImuAndJointsBecomeDatasetFiles) {
  // GIVEN a recording with 2 track arrays, 2 images, 3 IMU samples and 2 joint states.
  RecordingOptions o;
  o.output = (dir_ / "robot.mcap").string();
  {
    Recording rec(o, MessageDefinitions::builtin());
    ASSERT_TRUE(rec.start());
    const int tracks = rec.add_topic({"/ball/tracks", "msl_msgs/msg/BallTrackArray", "[]"});
    const int cam = rec.add_topic({"/camera/image_raw", "sensor_msgs/msg/Image", "[]"});
    const int imu = rec.add_topic({"/robot/imu", "sensor_msgs/msg/Imu", "[]"});
    const int joints = rec.add_topic({"/robot/joint_states", "sensor_msgs/msg/JointState", "[]"});
    for (int k = 0; k < 2; ++k) {
      msl_msgs::msg::BallTrackArray a;
      a.header().stamp(stamp(5'000'000'000 + k * 33'333'333));
      msl_msgs::msg::BallTrack t;
      t.id(7);
      t.phase(k == 0 ? msl_msgs::msg::BallTrack_Constants::PHASE_ML
                     : msl_msgs::msg::BallTrack_Constants::PHASE_EKF);
      t.measurement_count(8 + k);
      t.position().x(1.5);
      t.position().y(-2.25);
      t.position().z(0.75 + k);
      t.velocity().x(8);
      t.velocity().y(0.5);
      t.velocity().z(3);
      t.has_impact(k == 1);
      t.impact_time(stamp(5'800'000'000));
      t.impact_point().x(6.5);
      t.impact_point().y(-1.0);
      t.impact_covariance({0.04, 0, 0, 0.09});
      a.tracks().push_back(t);
      msl_msgs::msg::BallTrack lost;
      lost.id(3);
      lost.phase(msl_msgs::msg::BallTrack_Constants::PHASE_LOST);
      a.tracks().push_back(lost);
      const auto b = to_cdr(a);
      rec.write(tracks, k, k, b.data(), b.size());

      sensor_msgs::msg::Image img;
      img.header().stamp(stamp(5'000'000'000 + k * 33'333'333));
      img.height(4);
      img.width(6);
      img.encoding(k == 0 ? "bgr8" : "rgb8");
      img.step(18);
      for (int i = 0; i < 72; ++i) img.data().push_back(static_cast<std::uint8_t>(i * 3));
      const auto c = to_cdr(img);
      rec.write(cam, k, k, c.data(), c.size());

      sensor_msgs::msg::JointState j;
      j.header().stamp(stamp(5'000'000'000 + k * 10'000'000));
      j.name({"kicker", "left_wheel", "right_wheel"});
      j.position({0.5, 1.0 + k, -1.0 - k});
      const auto d = to_cdr(j);
      rec.write(joints, k, k, d.data(), d.size());
    }
    for (int k = 0; k < 3; ++k) {
      sensor_msgs::msg::Imu m;
      m.header().stamp(stamp(5'000'000'000 + k * 5'000'000));
      m.angular_velocity().z(0.25 * k);
      m.linear_acceleration().z(9.81);
      const auto e = to_cdr(m);
      rec.write(imu, k, k, e.data(), e.size());
    }
    ASSERT_TRUE(rec.close());
  }

  // WHEN exporting tracks and the dataset.
  McapReader reader;
  ASSERT_TRUE(reader.open(o.output));
  ExportOptions x;
  x.csv = {{"/ball/tracks", (dir_ / "tracks.csv").string()}};
  x.dataset_dir = (dir_ / "ds").string();
  x.data_only = true;  // no CameraInfo or /tf in this recording
  const auto r = export_recording(reader, x);

  // THEN every output has its rows, in the DATASET.md formats.
  EXPECT_EQ(r.rows.at("tracks.csv"), 4u);
  EXPECT_EQ(r.rows.at("cam0"), 2u);
  EXPECT_EQ(r.rows.at("imu0"), 3u);
  EXPECT_EQ(r.rows.at("joints0"), 2u);
  EXPECT_EQ(r.undecodable, 0u);
  EXPECT_TRUE(r.damage.empty());
  const auto tracks = lines(dir_ / "tracks.csv");
  ASSERT_EQ(tracks.size(), 5u);
  EXPECT_EQ(tracks[0], msl::dataset::kTrackCsvHeader);
  // msl-eval's tracks.csv rows (one writer: msl/dataset/track_csv.hpp)
  EXPECT_EQ(
      tracks[1],
      "5000000000,7,ml,8,1.500000,-2.250000,0.750000,8.000000,0.500000,3.000000,,,,,,0.0000,0.0000,0,aerial,"
      "0.0000,0.0000");
  EXPECT_EQ(
      tracks[2],
      "5000000000,3,lost,0,0.000000,0.000000,0.000000,0.000000,0.000000,0.000000,,,,,,0.0000,0.0000,0,aerial,"
      "0.0000,0.0000");
  EXPECT_EQ(tracks[3],
            "5033333333,7,ekf,9,1.500000,-2.250000,1.750000,8.000000,0.500000,3.000000,5800000000,6.500000,-"
            "1.000000,"
            "0.200000,0.300000,0.0000,0.0000,0,aerial,0.0000,0.0000");
  const auto cam = lines(dir_ / "ds" / "cam0" / "data.csv");
  ASSERT_EQ(cam.size(), 3u);
  EXPECT_EQ(cam[0], "#timestamp [ns],filename");
  EXPECT_EQ(cam[1], "5000000000,5000000000.png");
  const cv::Mat png0 =
      cv::imread((dir_ / "ds" / "cam0" / "data" / "5000000000.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png0.rows, 4);
  ASSERT_EQ(png0.cols, 6);
  EXPECT_EQ(png0.at<cv::Vec3b>(1, 2), cv::Vec3b(72, 75, 78));  // bgr8 stored as is: bytes 24..26 of row 1
  const cv::Mat png1 =
      cv::imread((dir_ / "ds" / "cam0" / "data" / "5033333333.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(png1.at<cv::Vec3b>(1, 2), cv::Vec3b(78, 75, 72));  // rgb8 turned into BGR
  const auto imu = lines(dir_ / "ds" / "imu0" / "data.csv");
  ASSERT_EQ(imu.size(), 4u);
  EXPECT_EQ(imu[0].rfind("#timestamp [ns],w_RS_S_x [rad s^-1]", 0), 0u);
  EXPECT_EQ(imu[3], "5010000000,0,0,0.5,0,0,9.81");
  const auto joints = lines(dir_ / "ds" / "joints0" / "data.csv");
  ASSERT_EQ(joints.size(), 3u);
  EXPECT_EQ(joints[0], "#timestamp [ns],left_wheel [rad],right_wheel [rad],kicker [rad]");
  EXPECT_EQ(joints[2], "5010000000,2,-2,0.5");  // by name, not by position in the message
}

TEST_F(ExportTest, WrongTypeForTheTrackCsvIsAnError) {
  RecordingOptions o;
  o.output = (dir_ / "x.mcap").string();
  {
    Recording rec(o, MessageDefinitions::builtin());
    ASSERT_TRUE(rec.start());
    const int t = rec.add_topic({"/ball/tracks", "sensor_msgs/msg/Imu", "[]"});
    const auto b = to_cdr(sensor_msgs::msg::Imu());
    rec.write(t, 1, 1, b.data(), b.size());
  }
  McapReader reader;
  ASSERT_TRUE(reader.open(o.output));
  ExportOptions x;
  x.csv = {{"/ball/tracks", (dir_ / "t.csv").string()}};
  EXPECT_THROW(export_recording(reader, x), std::runtime_error);
}

// A small robot recording with everything a dataset needs: 4 images at 30 fps, a CameraInfo, /tf (world ->
// base_link -> kicker -> camera), IMU at 200 Hz with an accelerometer covariance, joints at 100 Hz.
struct RobotRecording {
  bool camera_info = true;
  bool tf = true;
  std::string ns;  ///< every topic under this namespace (a team recording's robot)
};
// The camera mount of config/nav_fuser.yaml: camera optical frame -> kicker.
const double kMount[16] = {0.0, 0.17364817766693033, 0.984807753012208,   0.15, -1.0, 0.0, 0.0, 0.0,
                           0.0, -0.984807753012208,  0.17364817766693033, 0.6,  0.0,  0.0, 0.0, 1.0};

geometry_msgs::msg::Quaternion quaternion_of(const double* m) {  // row-major 3x3 in a 4x4, trace > 0 here
  geometry_msgs::msg::Quaternion q;
  const double w = 0.5 * std::sqrt(1 + m[0] + m[5] + m[10]);
  q.w(w);
  q.x((m[9] - m[6]) / (4 * w));
  q.y((m[2] - m[8]) / (4 * w));
  q.z((m[4] - m[1]) / (4 * w));
  return q;
}

geometry_msgs::msg::TransformStamped transform(std::int64_t t, const std::string& parent,
                                               const std::string& child, double x, double y, double z,
                                               geometry_msgs::msg::Quaternion q) {
  geometry_msgs::msg::TransformStamped tf;
  tf.header().stamp(stamp(t));
  tf.header().frame_id(parent);
  tf.child_frame_id(child);
  tf.transform().translation().x(x);
  tf.transform().translation().y(y);
  tf.transform().translation().z(z);
  tf.transform().rotation(q);
  return tf;
}

void write_robot_recording(const std::string& path, const RobotRecording& what) {
  RecordingOptions o;
  o.output = path;
  Recording rec(o, MessageDefinitions::builtin());
  ASSERT_TRUE(rec.start());
  const int cam = rec.add_topic({what.ns + "/camera/image_raw", "sensor_msgs/msg/Image", "[]"});
  const int info = rec.add_topic({what.ns + "/camera/camera_info", "sensor_msgs/msg/CameraInfo", "[]"});
  const int tf = rec.add_topic({what.ns + "/tf", "tf2_msgs/msg/TFMessage", "[]"});
  const int imu = rec.add_topic({what.ns + "/robot/imu", "sensor_msgs/msg/Imu", "[]"});
  const int joints = rec.add_topic({what.ns + "/robot/joint_states", "sensor_msgs/msg/JointState", "[]"});
  const std::int64_t t0 = 7'000'000'000;
  for (int k = 0; k < 4; ++k) {
    const std::int64_t t = t0 + k * 33'333'333 + (k > 1 ? 1 : 0);  // 30 fps as integer ns
    sensor_msgs::msg::Image img;
    img.header().stamp(stamp(t));
    img.header().frame_id("camera");
    img.height(4);
    img.width(6);
    img.encoding("bgr8");
    img.step(18);
    img.data().assign(72, 9);
    const auto c = to_cdr(img);
    rec.write(cam, t, t, c.data(), c.size());
    if (what.camera_info) {
      sensor_msgs::msg::CameraInfo ci;
      ci.header() = img.header();
      ci.width(640);
      ci.height(480);
      ci.distortion_model("plumb_bob");
      ci.d({-0.05, 0.01, 0.001, -0.002, 0.0});
      ci.k({554.5, 0, 320.25, 0, 553.75, 240.5, 0, 0, 1});
      const auto e = to_cdr(ci);
      rec.write(info, t, t, e.data(), e.size());
    }
  }
  for (int k = 0; k < 10; ++k) {
    const std::int64_t t = t0 + k * 5'000'000;
    sensor_msgs::msg::Imu m;
    m.header().stamp(stamp(t));
    m.header().frame_id("imu");
    m.linear_acceleration().z(9.81);
    m.linear_acceleration_covariance()[0] = 2.0e-3 * 2.0e-3 * 200;  // density 2e-3 at 200 Hz
    const auto e = to_cdr(m);
    rec.write(imu, t, t, e.data(), e.size());
    if (k % 2) continue;
    sensor_msgs::msg::JointState j;
    j.header().stamp(stamp(t));
    j.name({"left_wheel", "right_wheel", "kicker"});
    j.position({0.1 * k, -0.1 * k, 0.0});
    const auto d = to_cdr(j);
    rec.write(joints, t, t, d.data(), d.size());
    if (!what.tf) continue;
    tf2_msgs::msg::TFMessage m2;
    geometry_msgs::msg::Quaternion yaw;
    yaw.z(std::sin(0.15 + 0.01 * k));  // theta = 0.3 rad at the first message, then turning
    yaw.w(std::cos(0.15 + 0.01 * k));
    m2.transforms().push_back(transform(t, "world", "base_link", -10.2 + 0.01 * k, 0.5, 0, yaw));
    m2.transforms().push_back(transform(t, "base_link", "kicker", 0, 0, 0, geometry_msgs::msg::Quaternion()));
    m2.transforms().push_back(transform(t, "kicker", "camera", 0.15, 0.0, 0.6, quaternion_of(kMount)));
    const auto f = to_cdr(m2);
    rec.write(tf, t, t, f.data(), f.size());
  }
  ASSERT_TRUE(rec.close());
}

YAML::Node load_yaml(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "%YAML:1.0") << p;
  ss << in.rdbuf();
  return YAML::Load(ss.str());
}

TEST_F(ExportTest, SensorFilesComeFromCameraInfoTfStampsAndTheNavConfig) {
  const auto mcap = (dir_ / "robot.mcap").string();
  write_robot_recording(mcap, {});
  {
    std::ofstream nav(dir_ / "nav.yaml");
    nav << "wheels: {radius_m: 0.06, separation_m: 0.42, encoder_ticks_per_rev: 2048}\n"
           "gyro: {noise_density: 3.0e-4, bias_random_walk: 1.0e-5}\n";
  }
  McapReader reader;
  ASSERT_TRUE(reader.open(mcap));
  ExportOptions x;
  x.dataset_dir = (dir_ / "ds").string();
  x.sensors = load_sensor_config((dir_ / "nav.yaml").string());
  x.source_name = mcap;
  const auto r = export_recording(reader, x);
  for (const auto& line : r.provenance) std::printf("%s\n", line.c_str());
  EXPECT_EQ(r.rows.at("cam0"), 4u);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "ds.partial"));

  const auto cam = load_yaml(dir_ / "ds" / "cam0" / "sensor.yaml");
  EXPECT_EQ(cam["sensor_type"].as<std::string>(), "camera");
  EXPECT_EQ(cam["rate_hz"].as<double>(), 30.0);
  EXPECT_EQ(cam["resolution"].as<std::vector<int>>(), (std::vector<int>{640, 480}));
  EXPECT_EQ(cam["camera_model"].as<std::string>(), "pinhole");
  EXPECT_EQ(cam["intrinsics"].as<std::vector<double>>(), (std::vector<double>{554.5, 553.75, 320.25, 240.5}));
  EXPECT_EQ(cam["distortion_model"].as<std::string>(), "radial-tangential");
  EXPECT_EQ(cam["distortion_coefficients"].as<std::vector<double>>(),
            (std::vector<double>{-0.05, 0.01, 0.001, -0.002}));
  const auto T = cam["T_BS"]["data"].as<std::vector<double>>();
  ASSERT_EQ(T.size(), 16u);
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(T[static_cast<std::size_t>(i)], kMount[i], 1e-12) << i;

  const auto imu = load_yaml(dir_ / "ds" / "imu0" / "sensor.yaml");
  EXPECT_EQ(imu["rate_hz"].as<double>(), 200.0);
  EXPECT_EQ(imu["gyroscope_noise_density"].as<double>(), 3.0e-4);
  EXPECT_EQ(imu["gyroscope_random_walk"].as<double>(), 1.0e-5);
  EXPECT_NEAR(imu["accelerometer_noise_density"].as<double>(), 2.0e-3, 1e-12);
  EXPECT_EQ(imu["T_BS"]["data"].as<std::vector<double>>()[0], 1.0);

  const auto joints = load_yaml(dir_ / "ds" / "joints0" / "sensor.yaml");
  EXPECT_EQ(joints["wheel_radius"].as<double>(), 0.06);
  EXPECT_EQ(joints["wheel_separation"].as<double>(), 0.42);
  EXPECT_EQ(joints["encoder_ticks_per_rev"].as<std::uint32_t>(), 2048u);
  EXPECT_EQ(joints["rate_hz"].as<double>(), 100.0);

  const auto robot = load_yaml(dir_ / "ds" / "robot.yaml");
  EXPECT_NEAR(robot["x"].as<double>(), -10.2, 1e-12);  // the first world -> base_link, not a later one
  EXPECT_NEAR(robot["y"].as<double>(), 0.5, 1e-12);
  EXPECT_NEAR(robot["theta"].as<double>(), 0.3, 1e-12);

  // Where each value came from is said.
  const std::string all = [&] {
    std::string s;
    for (const auto& l : r.provenance) s += l + "\n";
    return s;
  }();
  EXPECT_NE(
      all.find("intrinsics, distortion, resolution: first sensor_msgs/msg/CameraInfo on /camera/camera_info"),
      std::string::npos);
  EXPECT_NE(all.find("T_BS: first /tf transform kicker -> camera"), std::string::npos);
  EXPECT_NE(all.find("encoder_ticks_per_rev 2048: nav fuser config " + (dir_ / "nav.yaml").string()),
            std::string::npos);
  EXPECT_NE(all.find("robot.yaml x -10.2, y 0.5, theta 0.3: first /tf transform world -> base_link"),
            std::string::npos);
}

TEST_F(ExportTest, MissingCameraInfoAndTfIsAnErrorThatNamesThemAndWritesNothing) {
  const auto mcap = (dir_ / "bare.mcap").string();
  write_robot_recording(mcap, {false, false, ""});
  McapReader reader;
  ASSERT_TRUE(reader.open(mcap));
  ExportOptions x;
  x.dataset_dir = (dir_ / "ds").string();
  x.source_name = mcap;
  std::string error;
  try {
    export_recording(reader, x);
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  std::printf("%s\n", error.c_str());
  EXPECT_NE(error.find("sensor_msgs/msg/CameraInfo on /camera/camera_info (camera intrinsics)"),
            std::string::npos);
  EXPECT_NE(error.find("the /tf transform kicker -> camera (camera mount T_BS)"), std::string::npos);
  EXPECT_NE(error.find("a /tf transform world -> base_link or /odom (initial robot pose)"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "ds"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "ds.partial"));

  // An existing non-empty folder is never written into.
  std::filesystem::create_directories(dir_ / "full");
  std::ofstream(dir_ / "full" / "keep.txt") << "x";
  x.dataset_dir = (dir_ / "full").string();
  x.data_only = true;
  EXPECT_THROW(export_recording(reader, x), std::runtime_error);
  EXPECT_EQ(lines(dir_ / "full" / "keep.txt"), std::vector<std::string>{"x"});
}

// A team recording: each robot's topics under its namespace become its folder, team.yaml lists them; a robot
// whose topics are missing is named and nothing is left at DIR.
TEST_F(ExportTest, TeamRecordingBecomesATeamFolderAndAMissingRobotIsNamed) {
  const auto mcap = (dir_ / "team.mcap").string();
  write_robot_recording(mcap, {true, true, "/robot2"});
  McapReader reader;
  ASSERT_TRUE(reader.open(mcap));
  ExportOptions x;
  x.dataset_dir = (dir_ / "team").string();
  x.source_name = mcap;
  EXPECT_EQ(robot_options(x, "/robot2").imu_topic, "/robot2/robot/imu");
  const auto r = export_team_recording(reader, x, {{"/robot2", SensorConfig{}}});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].rows.at("cam0"), 4u);
  EXPECT_EQ(lines(dir_ / "team" / "team.yaml").back(), "robots: [robot2]");
  EXPECT_TRUE(std::filesystem::exists(dir_ / "team" / "robot2" / "cam0" / "sensor.yaml"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "team.partial"));

  x.dataset_dir = (dir_ / "team2").string();
  std::string error;
  try {
    export_team_recording(reader, x, {{"/robot2", SensorConfig{}}, {"/robot1", SensorConfig{}}});
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  EXPECT_EQ(error.rfind("/robot1: ", 0), 0u) << error;
  EXPECT_NE(error.find("/robot1/camera/camera_info"), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "team2"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "team2.partial"));
  EXPECT_THROW(export_team_recording(reader, x, {{"robot1", SensorConfig{}}}), std::runtime_error);
}

}  // namespace
}  // namespace msl::recorder
