// trajectory_estimator: /ball/candidates + camera poses (/tf or /odom) + /camera/camera_info -> /ball/tracks,
// /ball/markers. The node converts messages; the TrackManager core does the estimation.
#include "estimator_node.hpp"
#include "msl/common/signals.hpp"

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  msl::trajectory_estimator::EstimatorParams core;
  msl::trajectory_estimator::EstimatorNodeParams settings;
  msl::params::ParameterSet params("trajectory_estimator");
  msl::trajectory_estimator::declare_estimator_params(params, &core, &settings);
  msl::runtime::NodeOptions options;
  const auto finish = [&] { msl::trajectory_estimator::finish_estimator_params(&settings, &core); };
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options, finish)) return *code;

  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });
  msl::trajectory_estimator::EstimatorNode estimator(node, core, settings);
  node.spin();
  node.log().info(estimator.summary());
  return 0;
}
