// Test helper for video_source.sh: prints every sensor_msgs/Image on a topic (stamp, size, encoding, step,
// bytes, frame_id, FNV-1a of the data), the camera_info it sees and the status changes of one node on
// /diagnostics. Stops after `expect` images, `idle_timeout_s` after the last one, or `timeout_s`.
#include <diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h>
#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>

#include <cinttypes>
#include <cstdio>

#include "msl/common/node.hpp"
#include "msl/common/ros_time.hpp"
#include "msl/common/signals.hpp"

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  std::string topic = "/camera/image_raw", diag_name = "camera_driver";
  std::int64_t expect = 0;
  double timeout_s = 30.0, idle_timeout_s = 2.0;
  msl::params::ParameterSet params("image_listener");
  params.declare("topic", &topic, "sensor_msgs/Image topic");
  params.declare("expect", &expect, "stop after this many images; 0 = on idle or timeout").range(0, 1e9);
  params.declare("timeout_s", &timeout_s, "stop after [s] in any case").range(0.1, 3600);
  params.declare("idle_timeout_s", &idle_timeout_s, "stop [s] after the last image").range(0.05, 600);
  bool print_arrival = false;
  params.declare("print_arrival", &print_arrival, "also print 'arrival <stamp> <wall clock ns>' per image");
  params.declare("diagnostics_name", &diag_name,
                 "print status changes of /diagnostics names containing this");
  msl::runtime::NodeOptions options;
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options)) return *code;

  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });
  std::int64_t received = 0;
  auto last = std::chrono::steady_clock::now();
  node.create_subscription<sensor_msgs::msg::ImagePubSubType>(
      topic, msl::qos::sensor_data(100),
      [&](const sensor_msgs::msg::Image& m, const msl::runtime::SampleMeta&) {
        std::uint64_t h = 1469598103934665603ull;
        for (const std::uint8_t b : m.data()) h = (h ^ b) * 1099511628211ull;
        std::printf("image %lld %u %u %s %u %zu %s %016" PRIx64 "\n",
                    static_cast<long long>(msl::runtime::from_ros_time(m.header().stamp())), m.width(),
                    m.height(), m.encoding().c_str(), m.step(), m.data().size(),
                    m.header().frame_id().c_str(), h);
        if (print_arrival)
          std::printf("arrival %lld %lld\n", static_cast<long long>(msl::runtime::from_ros_time(m.header().stamp())),
                      static_cast<long long>(msl::runtime::Node::now()));
        std::fflush(stdout);
        ++received;
        last = std::chrono::steady_clock::now();
      });
  bool info_seen = false;
  node.create_subscription<sensor_msgs::msg::CameraInfoPubSubType>(
      msl::topics::kCameraInfo, [&](const sensor_msgs::msg::CameraInfo& c, const msl::runtime::SampleMeta&) {
        if (info_seen) return;
        info_seen = true;
        std::printf("camera_info %u %u %s fx %.3f fy %.3f cx %.3f cy %.3f k1 %.4f\n", c.width(), c.height(),
                    c.distortion_model().c_str(), c.k()[0], c.k()[4], c.k()[2], c.k()[5],
                    c.d().empty() ? 0.0 : c.d()[0]);
        std::fflush(stdout);
      });
  std::string last_status;
  node.create_subscription<diagnostic_msgs::msg::DiagnosticArrayPubSubType>(
      msl::topics::kDiagnostics,
      [&](const diagnostic_msgs::msg::DiagnosticArray& a, const msl::runtime::SampleMeta&) {
        for (const auto& s : a.status()) {
          if (s.name().find(diag_name) == std::string::npos) continue;
          const std::string line = std::to_string(s.level()) + " " + s.message();
          if (line == last_status) continue;
          last_status = line;
          std::printf("diagnostics %s level %s\n", s.name().c_str(), line.c_str());
          std::fflush(stdout);
        }
      });
  node.log().info("running: listening on " + node.topic_name(topic));
  const auto start = std::chrono::steady_clock::now();
  while (node.spin_once(std::chrono::milliseconds(20))) {
    const auto now = std::chrono::steady_clock::now();
    if (now - start > std::chrono::duration<double>(timeout_s)) break;
    if (received > 0 && now - last > std::chrono::duration<double>(idle_timeout_s)) break;
    if (expect > 0 && received >= expect) break;
  }
  // A little longer for the publisher's last diagnostics.
  for (int i = 0; i < 10; ++i) node.spin_once(std::chrono::milliseconds(20));
  std::printf("listener: received %lld images\n", static_cast<long long>(received));
  return 0;
}
