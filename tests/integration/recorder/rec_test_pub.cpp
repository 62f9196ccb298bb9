// Test publisher for the recorder: camera 640x480 bgr8, IMU and joint states at fixed rates for a given time,
// with the topics' own QoS (best effort). Every field is a function of the sample index i, and the stamp is
// 1000 s + i * period, so a reader of the recording can recompute each published value (see
// tests/mcap_verify/verify.mjs, which has the same formulas). Prints "published <topic> <count>" per topic.
#include <diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>
#include <sensor_msgs/msg/ImuPubSubTypes.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <thread>

#include "msl/common/node.hpp"
#include "msl/common/ros_time.hpp"
#include "msl/common/signals.hpp"

namespace {
struct Params {
  double duration_s = 60.0;
  double camera_hz = 30.0;
  double imu_hz = 200.0;
  double joints_hz = 100.0;
  std::uint32_t width = 640;
  std::uint32_t height = 480;
  int wait_for_subscribers = 1;
  double match_timeout_s = 20.0;
};
constexpr msl::TimeNs kBase = 1000 * msl::kNsPerSecond;
}  // namespace

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  Params p;
  msl::params::ParameterSet params("rec_test_pub");
  params.declare("duration_s", &p.duration_s, "publishing time [s]").range(0.1, 86400);
  params.declare("camera_hz", &p.camera_hz, "image rate [Hz]").range(0.1, 1000);
  params.declare("imu_hz", &p.imu_hz, "IMU rate [Hz]").range(0.1, 10000);
  params.declare("joints_hz", &p.joints_hz, "joint state rate [Hz]").range(0.1, 10000);
  params.declare("width", &p.width, "image width [px]").range(1, 8192);
  params.declare("height", &p.height, "image height [px]").range(1, 8192);
  params.declare("wait_for_subscribers", &p.wait_for_subscribers, "matched readers per topic before starting")
      .range(0, 100);
  params.declare("match_timeout_s", &p.match_timeout_s, "give up waiting [s]").range(0, 600);
  msl::runtime::NodeOptions options;
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options)) return *code;
  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });

  std::map<std::string, bool> reported;
  node.create_subscription<diagnostic_msgs::msg::DiagnosticArrayPubSubType>(
      msl::topics::kDiagnostics,
      [&reported](const diagnostic_msgs::msg::DiagnosticArray& a, const msl::runtime::SampleMeta&) {
        for (const auto& s : a.status()) {
          if (s.level() != diagnostic_msgs::msg::DiagnosticStatus_Constants::ERROR || reported[s.name()])
            continue;
          reported[s.name()] = true;
          std::printf("diagnostics error %s: %s\n", s.name().c_str(), s.message().c_str());
          std::fflush(stdout);
        }
      });
  auto cam = node.create_publisher<sensor_msgs::msg::ImagePubSubType>(msl::topics::kImageRaw);
  auto imu = node.create_publisher<sensor_msgs::msg::ImuPubSubType>(msl::topics::kImu);
  auto joints = node.create_publisher<sensor_msgs::msg::JointStatePubSubType>(msl::topics::kJointStates);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(p.match_timeout_s);
  while (node.ok() && (cam->matched() < p.wait_for_subscribers || imu->matched() < p.wait_for_subscribers ||
                       joints->matched() < p.wait_for_subscribers)) {
    if (std::chrono::steady_clock::now() > deadline) {
      std::fprintf(stderr, "rec_test_pub: subscribers did not match within %.0f s\n", p.match_timeout_s);
      return 1;
    }
    node.spin_once(std::chrono::milliseconds(10));
  }
  // Matching is symmetric only after both sides processed discovery: give the readers a moment.
  for (int i = 0; i < 50 && node.ok(); ++i) node.spin_once(std::chrono::milliseconds(10));

  const msl::TimeNs cam_period = msl::kNsPerSecond / static_cast<msl::TimeNs>(p.camera_hz);
  const msl::TimeNs imu_period = msl::kNsPerSecond / static_cast<msl::TimeNs>(p.imu_hz);
  const msl::TimeNs joint_period = msl::kNsPerSecond / static_cast<msl::TimeNs>(p.joints_hz);
  const auto n_cam = static_cast<std::uint64_t>(std::llround(p.duration_s * p.camera_hz));
  const auto n_imu = static_cast<std::uint64_t>(std::llround(p.duration_s * p.imu_hz));
  const auto n_joint = static_cast<std::uint64_t>(std::llround(p.duration_s * p.joints_hz));

  sensor_msgs::msg::Image image;
  image.header().frame_id("camera");
  image.height(p.height);
  image.width(p.width);
  image.encoding("bgr8");
  image.step(p.width * 3);
  image.data().resize(std::size_t{p.width} * p.height * 3);
  for (std::size_t k = 0; k < image.data().size(); ++k) image.data()[k] = static_cast<std::uint8_t>(k * 7);
  sensor_msgs::msg::Imu imu_msg;
  imu_msg.header().frame_id("imu");
  sensor_msgs::msg::JointState joint_msg;
  joint_msg.header().frame_id("base_link");
  joint_msg.name({"left_wheel", "right_wheel", "kicker"});

  std::uint64_t i_cam = 0, i_imu = 0, i_joint = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  while (node.ok() && (i_cam < n_cam || i_imu < n_imu || i_joint < n_joint)) {
    const msl::TimeNs t_cam = i_cam < n_cam ? static_cast<msl::TimeNs>(i_cam) * cam_period : INT64_MAX;
    const msl::TimeNs t_imu = i_imu < n_imu ? static_cast<msl::TimeNs>(i_imu) * imu_period : INT64_MAX;
    const msl::TimeNs t_joint =
        i_joint < n_joint ? static_cast<msl::TimeNs>(i_joint) * joint_period : INT64_MAX;
    const msl::TimeNs t = std::min({t_cam, t_imu, t_joint});
    std::this_thread::sleep_until(wall0 + std::chrono::nanoseconds(t));
    if (t == t_imu) {
      const double i = static_cast<double>(i_imu);
      imu_msg.header().stamp(msl::runtime::to_ros_time(kBase + t));
      imu_msg.orientation().x(0);
      imu_msg.orientation().y(0);
      imu_msg.orientation().z(std::sin(i * 0.001));
      imu_msg.orientation().w(std::cos(i * 0.001));
      imu_msg.orientation_covariance()[0] = i;
      imu_msg.angular_velocity().x(i * 0.001);
      imu_msg.angular_velocity().y(-i * 0.002);
      imu_msg.angular_velocity().z(0.5);
      imu_msg.linear_acceleration().x(0.1);
      imu_msg.linear_acceleration().y(0.2);
      imu_msg.linear_acceleration().z(9.81 + i * 1e-4);
      imu->publish(imu_msg);
      ++i_imu;
    } else if (t == t_joint) {
      const double i = static_cast<double>(i_joint);
      joint_msg.header().stamp(msl::runtime::to_ros_time(kBase + t));
      joint_msg.position({i * 0.01, -i * 0.01, i * 0.001});
      joint_msg.velocity({1.0, -1.0, 0.1});
      joints->publish(joint_msg);
      ++i_joint;
    } else {
      image.header().stamp(msl::runtime::to_ros_time(kBase + t));
      for (int b = 0; b < 4; ++b) image.data()[b] = static_cast<std::uint8_t>(i_cam >> (8 * b));
      cam->publish(image);
      ++i_cam;
    }
    node.spin_once(std::chrono::nanoseconds(0));
  }
  for (int i = 0; i < 50 && node.ok(); ++i) node.spin_once(std::chrono::milliseconds(10));
  std::printf(
      "published /camera/image_raw %llu\npublished /robot/imu %llu\npublished /robot/joint_states %llu\n",
      static_cast<unsigned long long>(cam->published()), static_cast<unsigned long long>(imu->published()),
      static_cast<unsigned long long>(joints->published()));
  std::fflush(stdout);
  return (cam->failed() || imu->failed() || joints->failed()) ? 1 : 0;
}
