// msl_nav_fuser: wheel odometry + gyro -> /odom and /tf (world -> base_link -> kicker -> camera).
#include <cstdio>

#include "msl/common/node.hpp"
#include "msl/common/signals.hpp"
#include "nav_fuser_node.hpp"
#include "nav_fuser_params.hpp"

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  msl::nav_fuser::NavFuserNodeParams p;
  msl::params::ParameterSet params("nav_fuser");
  msl::nav_fuser::declare_parameters(params, &p);
  msl::runtime::NodeOptions options;
  options.name = "nav_fuser";
  const auto finish = [&p] { msl::nav_fuser::finalize(&p); };
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options, finish)) return *code;

  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });
  msl::nav_fuser::NavFuserNode fuser(node, p);
  node.log().info("running: fusing " + node.topic_name(msl::topics::kJointStates.name) + " + " +
                  node.topic_name(msl::topics::kImu.name));
  node.spin();
  std::printf("%s\n", fuser.summary().c_str());
  return 0;
}
