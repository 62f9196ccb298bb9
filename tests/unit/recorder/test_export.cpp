// msl-export: the track CSV of DATASET.md from BallTrackArray messages, and a dataset folder (cam0 PNGs,
// imu0 and joints0 CSVs) from Image, Imu and JointState messages, read back from a real MCAP file. Messages
// are serialised with the generated types' CDR code, as a DDS writer would.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>
#include <msl_msgs/msg/BallTrackArray.h>
#include <sensor_msgs/msg/Image.h>
#include <sensor_msgs/msg/Imu.h>
#include <sensor_msgs/msg/JointState.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "exporter.hpp"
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
  EXPECT_EQ(tracks[0] + "\n", track_csv_header());
  EXPECT_EQ(tracks[1], "5000000000,7,ml,8,1.5,-2.25,0.75,8,0.5,3,,,,,");
  EXPECT_EQ(tracks[2], "5000000000,3,lost,0,0,0,0,0,0,0,,,,,");
  EXPECT_EQ(tracks[3], "5033333333,7,ekf,9,1.5,-2.25,1.75,8,0.5,3,5800000000,6.5,-1,0.2,0.3");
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

}  // namespace
}  // namespace msl::recorder
