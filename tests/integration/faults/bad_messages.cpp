// Malformed messages on each node's input topics (issue 15), over real DDS: ball_detector (images,
// camera_info; its candidates on /detector/candidates), nav_fuser under /nav (IMU, joint states) and
// trajectory_estimator (candidates, camera_info, /tf) run as their own processes; this one publishes bad
// messages of every kind, then a valid stream, and reads their /diagnostics and outputs. Exit 0 when every
// kind is counted under its key by the node that got it and the valid messages after the bad ones are
// processed (outputs received); prints one line per check.
#include <diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h>
#include <msl_msgs/msg/BallCandidateArrayPubSubTypes.h>
#include <msl_msgs/msg/BallTrackArrayPubSubTypes.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>
#include <sensor_msgs/msg/ImuPubSubTypes.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <tf2_msgs/msg/TFMessagePubSubTypes.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <string>

#include "msl/common/node.hpp"
#include "msl/common/ros_time.hpp"
#include "msl/common/signals.hpp"

using msl::TimeNs;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

sensor_msgs::msg::CameraInfo camera_info(double fx, std::uint32_t width) {
  sensor_msgs::msg::CameraInfo info;
  info.header().frame_id("camera");
  info.width(width);
  info.height(480);
  info.distortion_model("plumb_bob");
  info.d({0, 0, 0, 0, 0});
  info.k({fx, 0, 320, 0, 554, 240, 0, 0, 1});
  info.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  info.p({fx, 0, 320, 0, 0, 554, 240, 0, 0, 0, 1, 0});
  return info;
}

sensor_msgs::msg::Image image(TimeNs stamp, const std::string& encoding, std::uint32_t width,
                              std::uint32_t step, std::size_t bytes) {
  sensor_msgs::msg::Image m;
  m.header().stamp(msl::runtime::to_ros_time(stamp));
  m.header().frame_id("camera");
  m.width(width);
  m.height(width == 0 ? 0 : 480);
  m.encoding(encoding);
  m.step(step);
  m.data().assign(bytes, 90);
  return m;
}

sensor_msgs::msg::Imu imu(TimeNs stamp, double gyro_z, double accel_z) {
  sensor_msgs::msg::Imu m;
  m.header().stamp(msl::runtime::to_ros_time(stamp));
  m.header().frame_id("base_link");
  std::array<double, 9> none{};
  none[0] = -1.0;
  m.orientation_covariance(none);
  m.angular_velocity().z(gyro_z);
  m.linear_acceleration().z(accel_z);
  std::array<double, 9> cov{};
  cov[0] = cov[4] = cov[8] = 1e-4;
  m.angular_velocity_covariance(cov);
  m.linear_acceleration_covariance(cov);
  return m;
}

sensor_msgs::msg::JointState joints(TimeNs stamp, std::vector<std::string> names,
                                    std::vector<double> positions) {
  sensor_msgs::msg::JointState m;
  m.header().stamp(msl::runtime::to_ros_time(stamp));
  m.header().frame_id("base_link");
  m.name(std::move(names));
  m.position(std::move(positions));
  return m;
}

msl_msgs::msg::BallCandidateArray candidates(TimeNs stamp, double u, double radius) {
  msl_msgs::msg::BallCandidateArray m;
  m.header().stamp(msl::runtime::to_ros_time(stamp));
  m.header().frame_id("camera");
  msl_msgs::msg::BallCandidate c;
  c.u(u);
  c.v(240);
  c.radius(radius);
  c.centre_sigma(0.5);
  c.radius_sigma(0.5);
  c.score(0.9);
  m.candidates().push_back(c);
  return m;
}

// world -> camera: the camera 0.6 m up, looking along world x (optical z forward, x right, y down).
tf2_msgs::msg::TFMessage camera_pose(TimeNs stamp, double qw) {
  tf2_msgs::msg::TFMessage m;
  geometry_msgs::msg::TransformStamped t;
  t.header().stamp(msl::runtime::to_ros_time(stamp));
  t.header().frame_id("world");
  t.child_frame_id("camera");
  t.transform().translation().x(-10.0);
  t.transform().translation().z(0.6);
  t.transform().rotation().x(-0.5);
  t.transform().rotation().y(0.5);
  t.transform().rotation().z(-0.5);
  t.transform().rotation().w(qw);
  m.transforms().push_back(t);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  double match_timeout_s = 20.0;
  msl::params::ParameterSet params("bad_messages");
  params.declare("match_timeout_s", &match_timeout_s, "wait for the three nodes to match [s]").range(1, 120);
  msl::runtime::NodeOptions options;
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options)) return *code;
  msl::runtime::Node node(options);
  msl::runtime::NodeOptions nav_options = options;
  nav_options.ns = "/nav";
  nav_options.name = options.name + "_nav";
  msl::runtime::Node nav(nav_options);
  const auto on_signal = signals.on_signal([&](int) {
    node.request_shutdown();
    nav.request_shutdown();
  });

  auto image_pub = node.create_publisher<sensor_msgs::msg::ImagePubSubType>(msl::topics::kImageRaw);
  auto info_pub = node.create_publisher<sensor_msgs::msg::CameraInfoPubSubType>(msl::topics::kCameraInfo);
  auto cand_pub =
      node.create_publisher<msl_msgs::msg::BallCandidateArrayPubSubType>(msl::topics::kBallCandidates);
  auto tf_pub = node.create_publisher<tf2_msgs::msg::TFMessagePubSubType>(msl::topics::kTf);
  auto imu_pub = nav.create_publisher<sensor_msgs::msg::ImuPubSubType>(msl::topics::kImu);
  auto joints_pub = nav.create_publisher<sensor_msgs::msg::JointStatePubSubType>(msl::topics::kJointStates);

  std::map<std::string, std::map<std::string, std::string>> diagnostics;  // node -> latest key/values
  std::uint64_t detections = 0, tracks = 0, odometry = 0;
  // A namespaced node publishes its /diagnostics under its namespace.
  const auto on_diagnostics = [&](const diagnostic_msgs::msg::DiagnosticArray& a,
                                  const msl::runtime::SampleMeta&) {
    for (const auto& s : a.status())
      for (const auto& kv : s.values()) diagnostics[s.name()][kv.key()] = kv.value();
  };
  node.create_subscription<diagnostic_msgs::msg::DiagnosticArrayPubSubType>(msl::topics::kDiagnostics,
                                                                            on_diagnostics);
  nav.create_subscription<diagnostic_msgs::msg::DiagnosticArrayPubSubType>(msl::topics::kDiagnostics,
                                                                           on_diagnostics);
  // The detector publishes on its own topic here (bad_messages.sh): the estimator gets only ours.
  node.create_subscription<msl_msgs::msg::BallCandidateArrayPubSubType>(
      "/detector/candidates", msl::topics::kBallCandidates.qos,
      [&](const msl_msgs::msg::BallCandidateArray&, const msl::runtime::SampleMeta&) { ++detections; });
  node.create_subscription<msl_msgs::msg::BallTrackArrayPubSubType>(
      msl::topics::kBallTracks,
      [&](const msl_msgs::msg::BallTrackArray&, const msl::runtime::SampleMeta&) { ++tracks; });
  nav.create_subscription<nav_msgs::msg::OdometryPubSubType>(
      msl::topics::kOdom,
      [&](const nav_msgs::msg::Odometry&, const msl::runtime::SampleMeta&) { ++odometry; });

  const auto spin_for = [&](double seconds, const std::function<void(TimeNs)>& every_5ms) {
    const TimeNs until = msl::runtime::Node::now() + msl::from_seconds(seconds);
    TimeNs next = msl::runtime::Node::now();
    while (node.ok() && msl::runtime::Node::now() < until) {
      const TimeNs now = msl::runtime::Node::now();
      if (now >= next) {
        if (every_5ms) every_5ms(now);
        next += 5'000'000;
      }
      node.spin_once(std::chrono::milliseconds(1));
      nav.spin_once(std::chrono::nanoseconds(0));
    }
  };

  // Everyone matched: the detector and the estimator on camera_info, each node on its topics, and the
  // diagnostics of all three seen.
  const std::string det = "/ball_detector", est = "/trajectory_estimator", fuser = "/nav/nav_fuser";
  const auto seen_all = [&] {
    return diagnostics.count(det) && diagnostics.count(est) && diagnostics.count(fuser);
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(match_timeout_s);
  while (node.ok() &&
         (image_pub->matched() < 1 || info_pub->matched() < 2 || cand_pub->matched() < 1 ||
          tf_pub->matched() < 1 || imu_pub->matched() < 1 || joints_pub->matched() < 1 || !seen_all())) {
    if (std::chrono::steady_clock::now() > deadline) {
      std::string seen;
      for (const auto& [name, values] : diagnostics) seen += " " + name;
      std::fprintf(stderr,
                   "bad_messages: the nodes did not match within %.0f s: matched image %d camera_info %d "
                   "candidates %d tf %d imu %d joints %d; diagnostics of%s\n",
                   match_timeout_s, image_pub->matched(), info_pub->matched(), cand_pub->matched(),
                   tf_pub->matched(), imu_pub->matched(), joints_pub->matched(), seen.c_str());
      return 1;
    }
    spin_for(0.05, nullptr);
  }

  // Camera poses throughout (200 Hz), so candidate frames are processed and their content judged.
  int tick = 0;
  const auto poses = [&](TimeNs now) {
    ++tick;
    tf_pub->publish(camera_pose(now, 0.5));
  };
  // Bad camera_info first (each node must reject both), the valid one last (it is latched).
  spin_for(0.3, poses);
  info_pub->publish(camera_info(kNaN, 640));
  spin_for(0.2, poses);
  info_pub->publish(camera_info(554, 0));
  spin_for(0.2, poses);
  info_pub->publish(camera_info(554, 640));
  spin_for(0.3, poses);

  // Bad messages, 3 of each kind, 20 ms apart.
  const TimeNs t0 = msl::runtime::Node::now();
  TimeNs imu_stamp = t0, joint_stamp = t0;
  for (int i = 0; i < 3 && node.ok(); ++i) {
    const TimeNs now = msl::runtime::Node::now();
    // Images 20 ms apart: the reader keeps only the latest (sensor QoS), so a burst would hide some.
    image_pub->publish(image(now, "yuv422", 640, 1280, 640 * 480 * 2));  // unsupported encoding
    spin_for(0.02, poses);
    image_pub->publish(image(now, "bgr8", 640, 1920, 1000));  // data shorter than step x height
    spin_for(0.02, poses);
    image_pub->publish(image(now, "bgr8", 640, 100, 640 * 480 * 3));  // step shorter than a row
    spin_for(0.02, poses);
    image_pub->publish(image(now, "bgr8", 0, 0, 0));            // empty
    imu_pub->publish(imu(imu_stamp += 5'000'000, 0.0, 9.81));   // valid: the reference for the next ones
    imu_pub->publish(imu(imu_stamp += 5'000'000, kNaN, 9.81));  // NaN gyro
    imu_pub->publish(imu(imu_stamp += 5'000'000, 0.0, kInf));   // inf accelerometer
    imu_pub->publish(imu(imu_stamp - 20'000'000, 0.0, 9.81));   // older than the last valid one
    joints_pub->publish(
        joints(joint_stamp += 10'000'000, {"left_wheel", "right_wheel", "kicker"}, {0, kNaN, 0}));
    joints_pub->publish(joints(joint_stamp += 10'000'000, {"left_wheel"}, {0, 0, 0}));  // names != positions
    cand_pub->publish(candidates(now - 40'000'000, kNaN, 8.0));                         // NaN centre
    cand_pub->publish(candidates(now - 30'000'000, 320, -2.0));                         // negative radius
    cand_pub->publish(candidates(now - 35'000'000, 320, 8.0));  // older than the one before
    tf_pub->publish(camera_pose(now, kNaN));                    // NaN rotation
    spin_for(0.02, poses);
  }
  spin_for(0.3, poses);

  // The valid streams: images and candidates at 30 fps, IMU at 200 Hz, joints at 100 Hz, for 1.5 s.
  const std::uint64_t detections_before = detections, tracks_before = tracks, odometry_before = odometry;
  imu_stamp = msl::runtime::Node::now();
  joint_stamp = imu_stamp;
  spin_for(1.5, [&](TimeNs now) {
    poses(now);
    imu_pub->publish(imu(imu_stamp = now, 0.0, 9.81));
    if (tick % 2 == 0) joints_pub->publish(joints(now, {"left_wheel", "right_wheel", "kicker"}, {0, 0, 0}));
    if (tick % 7 == 0) {
      image_pub->publish(image(now, "bgr8", 640, 1920, 640 * 480 * 3));
      cand_pub->publish(candidates(now - 10'000'000, 320, 8.0));
    }
  });
  spin_for(2.5, poses);  // the last outputs and a diagnostics period or two

  const std::uint64_t valid_detections = detections - detections_before,
                      valid_tracks = tracks - tracks_before, valid_odometry = odometry - odometry_before;
  int failures = 0;
  const auto counter = [&](const std::string& who, const std::string& key) {
    const auto n = diagnostics.find(who);
    if (n == diagnostics.end()) return -1LL;
    const auto v = n->second.find(key);
    return v == n->second.end() ? -1LL : std::atoll(v->second.c_str());
  };
  const auto check = [&](const std::string& who, const std::string& what, long long got, long long at_least) {
    const bool ok = got >= at_least;
    failures += ok ? 0 : 1;
    std::printf("%s %-22s %-34s %lld (at least %lld)\n", ok ? "ok  " : "FAIL", who.c_str(), what.c_str(), got,
                at_least);
  };
  check(det, "frames_dropped_encoding", counter(det, "frames_dropped_encoding"), 3);
  check(det, "frames_dropped_truncated", counter(det, "frames_dropped_truncated"), 6);
  check(det, "frames_dropped_empty", counter(det, "frames_dropped_empty"), 3);
  check(det, "camera_info_rejected", counter(det, "camera_info_rejected"), 2);
  // Under the sanitizers the detector may not keep 30 fps (a full reader history drops frames): some suffice.
  check(det, "valid frames -> /ball/candidates", static_cast<long long>(valid_detections), 10);
  check(fuser, "rejected_non_finite", counter(fuser, "rejected_non_finite"), 9);
  check(fuser, "joints_malformed", counter(fuser, "joints_malformed"), 3);
  check(fuser, "rejected_out_of_order + _stale",
        counter(fuser, "rejected_out_of_order") + counter(fuser, "rejected_stale"), 3);
  check(fuser, "valid samples -> /nav/odom", static_cast<long long>(valid_odometry), 200);
  check(est, "camera_info_rejected", counter(est, "camera_info_rejected"), 2);
  check(est, "tf_rejected_non_finite", counter(est, "tf_rejected_non_finite"), 3);
  check(est, "candidates_rejected_non_finite", counter(est, "candidates_rejected_non_finite"), 3);
  check(est, "candidates_rejected_bad_radius", counter(est, "candidates_rejected_bad_radius"), 3);
  check(est, "frames_dropped_out_of_order", counter(est, "frames_dropped_out_of_order"), 3);
  check(est, "valid frames -> /ball/tracks", static_cast<long long>(valid_tracks), 35);
  return failures == 0 ? 0 : 1;
}
