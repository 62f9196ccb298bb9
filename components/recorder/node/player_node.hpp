// msl_player: republishes an MCAP recording (read with McapReader) on the recorded topics with the recorded
// types and QoS, at recorded timing (rate factor, start offset, loop) or as fast as possible. A truncated or
// corrupt file is reported and the part before the damage is played.
#pragma once

#include <string>
#include <vector>

#include "msl/common/node.hpp"

namespace msl::recorder {

struct PlayerParams {
  std::string input;                 ///< MCAP file
  std::vector<std::string> topics;   ///< ROS topics to play; empty = all
  std::vector<std::string> exclude;  ///< ROS topics not played
  double rate = 1.0;                 ///< playback speed factor (2 = twice as fast)
  bool as_fast_as_possible = false;  ///< ignore the recorded timing
  double start_offset_s = 0.0;       ///< skip this much of the recording [s] (log time)
  bool loop = false;                 ///< start over at the end
  int wait_for_subscribers = 0;      ///< wait until each played topic has this many matched readers
  double match_timeout_s = 10.0;     ///< give up waiting for them after [s]
  /// With wait_for_subscribers: then wait up to this long until every participant with a matched reader has
  /// confirmed it matched the player too (a best-effort reader that has not drops what it gets) [s]
  double confirm_timeout_s = 5.0;
  std::uint32_t default_depth = 10;  ///< writer depth when the recording does not say [samples]
  double linger_s = 1.0;             ///< keep the writers this long after the last message [s]
};

void declare_player_params(params::ParameterSet& set, PlayerParams* p);

/// Plays the file; returns the exit code (0 played all, 1 cannot open / nothing valid / match timeout,
/// 3 played the valid part of a damaged file).
int run_player(runtime::Node& node, const PlayerParams& params);

}  // namespace msl::recorder
