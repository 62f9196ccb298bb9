// msl_player: plays an MCAP recording back into DDS. See player_node.hpp.
#include <filesystem>
#include <stdexcept>

#include "msl/common/signals.hpp"
#include "player_node.hpp"

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  msl::recorder::PlayerParams p;
  msl::params::ParameterSet params("player");
  msl::recorder::declare_player_params(params, &p);
  msl::runtime::NodeOptions options;
  const auto finish = [&p] {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p.input, ec))
      throw std::invalid_argument("key 'input': no such file: " + p.input);
  };
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options, finish)) return *code;
  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });
  try {
    return msl::recorder::run_player(node, p);
  } catch (const std::exception& e) {
    node.log().error(e.what());
    return 1;
  }
}
