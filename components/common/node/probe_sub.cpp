// Transport probe, subscriber side: counts frames and measures stamp -> receipt latency (same host clock).
#include <sensor_msgs/msg/ImagePubSubTypes.h>

#include <algorithm>
#include <cstdio>
#include <set>

#include "msl/common/node.hpp"
#include "msl/common/ros_time.hpp"
#include "msl/common/signals.hpp"

namespace {
struct ProbeSubParams {
  std::string topic = "/camera/image_raw";
  std::string reliability = "best_effort";
  std::int64_t expect = 0;  // frames the publisher sends; 0 = do not judge
  double min_fraction = 0.99;
  double timeout_s = 30.0;
  double idle_timeout_s = 1.0;
  double skip_first_s = 0.0;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)];
}
}  // namespace

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  ProbeSubParams p;
  msl::params::ParameterSet params("probe_sub");
  params.declare("topic", &p.topic, "ROS topic of sensor_msgs/Image to count");
  params.declare("reliability", &p.reliability, "QoS reliability").choices({"best_effort", "reliable"});
  params.declare("expect", &p.expect, "frames expected; 0 = just report").range(0, 1e9);
  params.declare("min_fraction", &p.min_fraction, "fraction of expected frames needed for exit 0")
      .range(0, 1);
  params.declare("timeout_s", &p.timeout_s, "stop after [s] in any case").range(0.1, 86400);
  params
      .declare("idle_timeout_s", &p.idle_timeout_s, "stop when nothing arrived for [s] after the first frame")
      .range(0.05, 600);
  params.declare("skip_first_s", &p.skip_first_s, "ignore latency of frames in the first [s] (warm-up)")
      .range(0, 600);
  msl::runtime::NodeOptions options;
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options)) return *code;

  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });
  std::set<msl::TimeNs> stamps;
  std::vector<double> latency_ms;
  msl::TimeNs first = 0;
  auto last_rx = std::chrono::steady_clock::now();
  const msl::Qos qos = p.reliability == "reliable" ? msl::qos::reliable(10) : msl::qos::sensor_data(1);
  node.create_subscription<sensor_msgs::msg::ImagePubSubType>(
      p.topic, qos, [&](const sensor_msgs::msg::Image& image, const msl::runtime::SampleMeta&) {
        const msl::TimeNs now = msl::runtime::Node::now();
        const msl::TimeNs stamp = msl::runtime::from_ros_time(image.header().stamp());
        if (!first) first = stamp;
        stamps.insert(stamp);
        if (stamp - first >= msl::from_seconds(p.skip_first_s)) latency_ms.push_back((now - stamp) * 1e-6);
        last_rx = std::chrono::steady_clock::now();
        node.diagnostics().increment("frames_received");
      });
  node.log().info("running: counting " + node.topic_name(p.topic));

  const auto start = std::chrono::steady_clock::now();
  node.diagnostics().set_status(msl::runtime::Level::kOk, "counting");
  while (node.spin_once(std::chrono::milliseconds(20))) {
    const auto now = std::chrono::steady_clock::now();
    if (now - start > std::chrono::duration<double>(p.timeout_s)) break;
    if (!stamps.empty() && now - last_rx > std::chrono::duration<double>(p.idle_timeout_s)) break;
    if (p.expect > 0 && static_cast<std::int64_t>(stamps.size()) >= p.expect) break;
  }
  const auto received = static_cast<std::int64_t>(stamps.size());
  std::printf(
      "probe_sub: received %lld frames (expected %lld); latency p50 %.3f ms, p99 %.3f ms, max %.3f ms\n",
      static_cast<long long>(received), static_cast<long long>(p.expect), percentile(latency_ms, 0.5),
      percentile(latency_ms, 0.99), percentile(latency_ms, 1.0));
  if (p.expect > 0 && received < static_cast<std::int64_t>(p.min_fraction * p.expect + 0.5 - 1e-9)) return 1;
  return 0;
}
