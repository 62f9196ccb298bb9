// team_estimator: every configured robot's /<robot>/ball/observations + /<robot>/camera/camera_info ->
// /team/ball/tracks, /team/ball/markers. Runs on any robot or the coach laptop, namespace "".
#include <stdexcept>

#include "msl/common/signals.hpp"
#include "team_node.hpp"

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  msl::trajectory_estimator::EstimatorParams core = msl::team_estimator::team_estimator_params();
  msl::trajectory_estimator::EstimatorNodeParams estimator;
  msl::team_estimator::TeamNodeParams team;
  msl::params::ParameterSet params("team_estimator");
  msl::trajectory_estimator::declare_estimator_core_params(params, &core, &estimator);
  msl::team_estimator::declare_team_params(params, &team);
  msl::runtime::NodeOptions options;
  const auto finish = [&] {
    msl::trajectory_estimator::finish_estimator_params(&estimator, &core);
    (void)msl::team_estimator::team_params(team, core);  // a bad robot list is a configuration error
  };
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options, finish)) return *code;

  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });
  msl::team_estimator::TeamNode team_node(node, core, team);
  node.spin();
  node.log().info(team_node.summary());
  return 0;
}
