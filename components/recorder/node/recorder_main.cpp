// msl_recorder: records DDS topics into ros2-bag-compatible MCAP files. See recorder_node.hpp.
#include "msl/common/signals.hpp"
#include "recorder_node.hpp"

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  msl::recorder::RecorderParams p;
  msl::params::ParameterSet params("recorder");
  msl::recorder::declare_recorder_params(params, &p);
  msl::runtime::NodeOptions options;
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options)) return *code;
  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });
  msl::recorder::RecorderNode recorder(node, p);
  return recorder.run();
}
