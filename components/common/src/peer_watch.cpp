#include "msl/common/peer_watch.hpp"

#include <set>
#include <sstream>

#include "msl/common/node.hpp"

namespace msl::runtime {

void PeerWatch::on_discovery(const eprosima::fastrtps::rtps::ParticipantDiscoveryInfo& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  const auto key = info.info.m_guid.guidPrefix;
  std::lock_guard<std::mutex> lock(mutex_);
  if (info.status == Status::DISCOVERED_PARTICIPANT) {
    ++discovered_;
    auto& peer = peers_[key];
    peer.name = info.info.m_participantName.to_string();
    if (!peer.settled) peer.discovered = Clock::now();
  } else if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
    peers_.erase(key);
  }
}

#if HAVE_SECURITY
void PeerWatch::on_authentication(const eprosima::fastrtps::rtps::ParticipantAuthenticationInfo& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHENTICATION_STATUS;
  std::lock_guard<std::mutex> lock(mutex_);
  (info.status == Status::AUTHORIZED_PARTICIPANT ? authenticated_ : refused_) += 1;
  peers_[info.guid.guidPrefix].settled = true;
}
#endif

std::optional<std::string> PeerWatch::stuck(Clock::time_point now, double timeout_s) const {
  const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [key, peer] : peers_) {
    if (!peer.settled && peer.discovered != Clock::time_point{} && now - peer.discovered > timeout) {
      std::ostringstream out;
      out << (peer.name.empty() ? "unnamed" : peer.name) << " (" << key << ")";
      return out.str();
    }
  }
  return std::nullopt;
}

void PeerWatch::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  peers_.clear();
}

void PeerWatch::report(Diagnostics& d) const {
  std::lock_guard<std::mutex> lock(mutex_);
  d.set("dds_participants_discovered", std::to_string(discovered_));
  d.set("dds_participants_authenticated", std::to_string(authenticated_));
  d.set("dds_participants_refused", std::to_string(refused_));
  std::set<std::string> names;
  for (const auto& [key, peer] : peers_) names.insert(peer.name);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  d.set("dds_participants", list);
}

}  // namespace msl::runtime
