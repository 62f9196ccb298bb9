// Which participants a participant sees and, with DDS Security, which it authenticated or refused. With Fast
// DDS 2.9 and 8+ participants starting at once, 3 runs in 11 ended with one side of a pair authenticated and
// the other never (no error, no retry): Fast DDS takes a peer's handshake state out of its table while it
// handles one message and drops a message of that peer arriving meanwhile. Only a new participant (a new
// GUID) starts a new handshake, so the owner re-creates its participant when stuck() names a peer.
// Thread-safe: the listener calls come on DDS threads.
#pragma once

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>  // and ParticipantAuthenticationInfo
#include <fastrtps/config.h>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace msl::runtime {

class Diagnostics;

class PeerWatch {
 public:
  using Clock = std::chrono::steady_clock;

  void on_discovery(const eprosima::fastrtps::rtps::ParticipantDiscoveryInfo& info);
#if HAVE_SECURITY
  void on_authentication(const eprosima::fastrtps::rtps::ParticipantAuthenticationInfo& info);
#endif
  /// How often an owner re-creates its participant at most (a peer that never settles is not ours to fix).
  static constexpr int kMaxRecreations = 3;
  /// A peer discovered more than `timeout_s` before `now` that is neither authenticated nor refused, as
  /// "name (GUID prefix)".
  std::optional<std::string> stuck(Clock::time_point now, double timeout_s) const;
  /// Forgets the peers (a new participant of ours starts from nothing); the counts stay.
  void clear();
  /// dds_participants (names), dds_participants_discovered / _authenticated / _refused.
  void report(Diagnostics& diagnostics) const;

 private:
  struct Peer {
    std::string name;
    Clock::time_point discovered{};
    bool settled = false;  // authenticated or refused
  };
  mutable std::mutex mutex_;
  std::uint64_t discovered_ = 0, authenticated_ = 0, refused_ = 0;
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, Peer> peers_;
};

}  // namespace msl::runtime
