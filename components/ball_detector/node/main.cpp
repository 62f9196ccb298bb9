// msl_ball_detector: ball candidates from camera images (core: msl/ball_detector/ball_detector.hpp).
#include <cstdio>

#include "ball_detector_node.hpp"
#include "msl/common/signals.hpp"

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  msl::ball_detector::NodeConfig config;
  msl::params::ParameterSet params("ball_detector");
  msl::ball_detector::declare_parameters(params, &config);
  msl::runtime::NodeOptions options;
  options.name = "ball_detector";
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options)) return *code;

  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });
  msl::ball_detector::BallDetectorNode detector(node, config);
  node.create_subscription<sensor_msgs::msg::ImagePubSubType>(
      config.image_topic, msl::topics::kImageRaw.qos,
      [&detector](const sensor_msgs::msg::Image& image, const msl::runtime::SampleMeta&) {
        detector.on_image(image);
      });
  node.log().info("running: " + node.topic_name(config.image_topic) + " -> " +
                  node.topic_name(config.candidates_topic));
  node.spin();
  const auto& diag = node.diagnostics();
  std::printf(
      "ball_detector: processed %llu frames (%llu uncalibrated), %llu candidates, cone fits %llu, cone fit "
      "fallbacks %llu, camera_info received %llu rejected %llu, frames missed %llu\n",
      static_cast<unsigned long long>(diag.counter("frames_processed")),
      static_cast<unsigned long long>(diag.counter("frames_uncalibrated")),
      static_cast<unsigned long long>(diag.counter("candidates_published")),
      static_cast<unsigned long long>(diag.counter("calibrated_fits")),
      static_cast<unsigned long long>(diag.counter("calibrated_fit_fallbacks")),
      static_cast<unsigned long long>(diag.counter("camera_info_received")),
      static_cast<unsigned long long>(diag.counter("camera_info_rejected")),
      static_cast<unsigned long long>(diag.counter("frames_missed")));
  return 0;
}
