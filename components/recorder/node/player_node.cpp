#include "player_node.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "msl/recorder/mcap_reader.hpp"
#include "msl/recorder/message_definitions.hpp"
#include "msl/recorder/qos_profile.hpp"
#include "raw_participant.hpp"
#include "raw_type.hpp"

namespace msl::recorder {

namespace dds = eprosima::fastdds::dds;

void declare_player_params(params::ParameterSet& s, PlayerParams* p) {
  s.declare("input", &p->input, "MCAP file to play").required();
  s.declare("topics", &p->topics, "ROS topics to play; empty = all");
  s.declare("exclude", &p->exclude, "ROS topics not played");
  s.declare("rate", &p->rate, "playback speed factor").range(1e-3, 1e3);
  s.declare("as_fast_as_possible", &p->as_fast_as_possible, "ignore the recorded timing");
  s.declare("start_offset_s", &p->start_offset_s, "skip this much of the recording [s]").range(0, 1e7);
  s.declare("loop", &p->loop, "start over at the end");
  s.declare("wait_for_subscribers", &p->wait_for_subscribers,
            "matched readers each played topic needs before playing starts")
      .range(0, 100);
  s.declare("match_timeout_s", &p->match_timeout_s, "give up waiting for subscribers after [s]")
      .range(0, 3600);
  s.declare("confirm_timeout_s", &p->confirm_timeout_s,
            "then wait this long for their participants to confirm they matched the player too [s]")
      .range(0, 600);
  s.declare("default_depth", &p->default_depth, "writer depth when the recording has none [samples]")
      .range(1, 100000);
  s.declare("linger_s", &p->linger_s, "keep the writers after the last message [s]").range(0, 600);
}

namespace {

using eprosima::fastrtps::rtps::GuidPrefix_t;

/// The participants of the readers some writers have matched (DDS threads report, the node thread asks).
class MatchedParticipants : public dds::DataWriterListener {
 public:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& status) override {
    eprosima::fastrtps::rtps::GUID_t reader;
    eprosima::fastrtps::rtps::iHandle2GUID(reader, status.last_subscription_handle);
    std::lock_guard<std::mutex> lock(mutex_);
    int& matches = matches_[reader.guidPrefix];
    matches += status.current_count_change;
    if (matches <= 0) matches_.erase(reader.guidPrefix);
  }
  std::set<GuidPrefix_t> participants() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::set<GuidPrefix_t> out;
    for (const auto& [prefix, n] : matches_) out.insert(prefix);
    return out;
  }
  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    matches_.clear();
  }

 private:
  mutable std::mutex mutex_;
  std::map<GuidPrefix_t, int> matches_;
};

struct Output {
  std::string topic;
  dds::DataWriter* writer = nullptr;
  std::uint64_t published = 0;
};

Qos offered_qos(const std::string& metadata, std::uint32_t default_depth) {
  Qos q{Reliability::kBestEffort, Durability::kVolatile, 0};
  std::vector<OfferedQos> profiles;
  try {
    profiles = parse_offered_qos_profiles(metadata);
  } catch (const std::exception&) {
  }
  if (profiles.empty()) return Qos{Reliability::kReliable, Durability::kVolatile, default_depth};
  // Offer the strongest QoS any recorded publisher offered: every recorded subscriber then matches.
  for (const auto& p : profiles) {
    if (p.reliability == Reliability::kReliable) q.reliability = Reliability::kReliable;
    if (p.durability == Durability::kTransientLocal) q.durability = Durability::kTransientLocal;
    q.depth = std::max(q.depth, p.depth);
  }
  if (q.depth == 0) q.depth = default_depth;
  return q;
}

// A best-effort reader drops every sample of a writer it has not matched yet, and its participant can learn
// of our writers well after we learnt of it (one lost discovery packet, repaired at the next heartbeat): the
// first second of a replay would be lost without a word. Our side of the match says nothing about theirs; an
// acknowledgement does. Discovery announces our writers in the order we created them and a participant
// processes the announcements in that order, so a participant that acknowledges the marker (a
// ros_discovery_info writer created after every played one) has matched all of them. Our nodes and every
// ROS 2 participant read ros_discovery_info; a participant that does not is waited for, then warned about.
void confirm_readers(runtime::Node& node, const PlayerParams& p, const MatchedParticipants& played_readers,
                     const MatchedParticipants& marker_readers, dds::DataWriter* marker,
                     RawParticipant& raw) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                          std::chrono::duration<double>(p.confirm_timeout_s));
  std::size_t unconfirmed = 0;
  for (;;) {
    const auto marked = marker_readers.participants();
    unconfirmed = 0;
    for (const auto& prefix : played_readers.participants()) unconfirmed += marked.count(prefix) == 0;
    if (unconfirmed == 0 || !node.ok() || std::chrono::steady_clock::now() > end) break;
    node.spin_once(std::chrono::milliseconds(10));
  }
  RawSample sample;
  sample.bytes = runtime::graph_sample_without_nodes(raw.participant()->guid());
  bool acknowledged = marker->write(&sample);
  while (acknowledged && node.ok()) {
    if (marker->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 100000000)) ==
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      break;
    acknowledged = std::chrono::steady_clock::now() < end;
  }
  char within[48];
  std::snprintf(within, sizeof within, " within %.1f s", p.confirm_timeout_s);
  if (unconfirmed > 0)
    node.log().warn(
        std::to_string(unconfirmed) + (unconfirmed > 1 ? " participants" : " participant") +
        " with readers of the played topics did not confirm" + within +
        " that it matched the player (reads no ros_discovery_info): the first samples may be lost "
        "there");
  else if (!acknowledged)
    node.log().warn(std::string("the readers' participants did not confirm") + within +
                    " that they matched the player (no acknowledgement): their first samples may be lost");
}

}  // namespace

int run_player(runtime::Node& node, const PlayerParams& p) {
  McapReader reader;
  if (!reader.open(p.input)) {
    node.log().error(reader.error());
    return 1;
  }
  // Channels: from the summary of a closed file, else from one streaming pass (which also finds any damage).
  std::map<std::uint16_t, mcap::Channel> channels;
  std::map<std::uint16_t, mcap::Schema> schemas;
  std::string damage;
  std::uint64_t valid_messages = 0;
  TimeNs first_log_time = -1;
  if (auto summary = reader.read_summary(); summary && summary->statistics) {
    for (auto& c : summary->channels) channels[c.id] = c;
    for (auto& s : summary->schemas) schemas[s.id] = s;
    valid_messages = summary->statistics->message_count;
    first_log_time = static_cast<TimeNs>(summary->statistics->message_start_time);
  }
  if (channels.empty()) {
    node.log().warn(reader.summary_error().empty() ? p.input + ": no summary" : reader.summary_error());
    mcap::MessageView m;
    while (reader.next(&m)) {
      if (first_log_time < 0 || static_cast<TimeNs>(m.log_time) < first_log_time)
        first_log_time = static_cast<TimeNs>(m.log_time);
      ++valid_messages;
    }
    if (reader.end() == ReadEnd::kDamaged) damage = reader.error();
    channels = reader.channels();
    schemas = reader.schemas();
    reader.rewind();
    if (!damage.empty())
      node.log().error("damaged recording: " + damage + "; playing the " + std::to_string(valid_messages) +
                       " messages before it");
    else
      node.log().warn(p.input + " was not closed (no summary); playing its " +
                      std::to_string(valid_messages) + " messages");
  }
  if (valid_messages == 0) {
    node.log().error(p.input + ": no message to play" + (damage.empty() ? "" : " (" + damage + ")"));
    return 1;
  }

  // Before the participant: its writers report to them until it is gone.
  MatchedParticipants played_readers, marker_readers;
  RawParticipant raw(node.options(), qualified_name(node.options().ns, node.options().name) + "_raw");
  std::map<std::uint16_t, Output> outputs;
  for (const auto& [id, c] : channels) {
    const bool selected =
        (p.topics.empty() || std::find(p.topics.begin(), p.topics.end(), c.topic) != p.topics.end()) &&
        std::find(p.exclude.begin(), p.exclude.end(), c.topic) == p.exclude.end();
    if (!selected) continue;
    auto s = schemas.find(c.schema_id);
    const std::string dds_type = s == schemas.end() ? "" : dds_type_from_ros(s->second.name);
    if (c.message_encoding != "cdr" || dds_type.empty()) {
      node.log().warn("topic " + c.topic + ": not a ROS 2 CDR channel; skipped");
      continue;
    }
    auto meta = c.metadata.find("offered_qos_profiles");
    const Qos qos = offered_qos(meta == c.metadata.end() ? "" : meta->second, p.default_depth);
    Output out;
    out.topic = c.topic;
    outputs[id] = out;
    raw.create_writer("rt" + c.topic, dds_type, qos, &outputs[id].writer, &played_readers);
    node.log().info("playing " + c.topic + " [" + s->second.name + "]");
  }
  if (outputs.empty()) {
    node.log().error("none of the requested topics is in " + p.input);
    return 1;
  }
  // Created after every played writer: see confirm_readers.
  dds::DataWriter* marker = nullptr;
  raw.create_writer(kGraphTopic, runtime::graph_type_name(), kGraphQos, &marker, &marker_readers);

  auto next_handshake_check = std::chrono::steady_clock::now();
  const auto check_handshakes = [&] {
    if (std::chrono::steady_clock::now() < next_handshake_check) return;
    next_handshake_check = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    if (auto peer = raw.recover_stuck_handshake()) {
      played_readers.clear();  // the old writers' matches, not reported as lost
      marker_readers.clear();
      node.log().warn("playing participant: " + *peer +
                      " is neither authenticated nor refused (a lost DDS Security handshake): re-created it "
                      "with its writers");
    }
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(p.match_timeout_s);
  for (;;) {
    check_handshakes();
    bool all = true;
    for (auto& [id, o] : outputs) {
      dds::PublicationMatchedStatus st;
      o.writer->get_publication_matched_status(st);
      if (st.current_count < p.wait_for_subscribers) all = false;
    }
    if (all) break;
    if (!node.ok()) return 0;
    if (std::chrono::steady_clock::now() > deadline) {
      node.log().error("subscribers did not match within " + std::to_string(p.match_timeout_s) + " s");
      return 1;
    }
    node.spin_once(std::chrono::milliseconds(10));
  }

  if (p.wait_for_subscribers > 0) confirm_readers(node, p, played_readers, marker_readers, marker, raw);

  node.diagnostics().set_status(runtime::Level::kOk, "playing " + p.input);
  const TimeNs start = first_log_time + from_seconds(p.start_offset_s);
  RawSample sample;
  std::uint64_t total = 0;
  do {
    reader.rewind();
    const auto wall0 = std::chrono::steady_clock::now();
    mcap::MessageView m;
    while (node.ok() && reader.next(&m)) {
      auto it = outputs.find(m.channel_id);
      if (it == outputs.end() || static_cast<TimeNs>(m.log_time) < start) continue;
      if (!p.as_fast_as_possible) {
        const auto due = wall0 + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                     static_cast<double>(static_cast<TimeNs>(m.log_time) - start) / p.rate));
        while (node.ok() && std::chrono::steady_clock::now() < due)
          node.spin_once(std::min<std::chrono::nanoseconds>(due - std::chrono::steady_clock::now(),
                                                            std::chrono::milliseconds(50)));
      }
      check_handshakes();
      sample.view = m.data;
      sample.view_size = m.size;
      if (it->second.writer->write(&sample)) {
        ++it->second.published;
        ++total;
        node.diagnostics().increment(it->second.topic + " published");
      } else {
        node.diagnostics().increment(it->second.topic + " failed");
      }
    }
    if (reader.end() == ReadEnd::kDamaged && damage.empty()) {
      damage = reader.error();
      node.log().error("damaged recording: " + damage + "; played the messages before it");
    }
  } while (p.loop && node.ok());

  // Let reliable readers acknowledge before the writers go away.
  const auto linger_end =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(p.linger_s));
  for (auto& [id, o] : outputs) {
    const auto left = std::max<std::chrono::nanoseconds>(
        std::chrono::nanoseconds(0),
        std::chrono::duration_cast<std::chrono::nanoseconds>(linger_end - std::chrono::steady_clock::now()));
    o.writer->wait_for_acknowledgments(
        eprosima::fastrtps::Duration_t(static_cast<double>(left.count()) * 1e-9));
  }
  for (auto& [id, o] : outputs)
    std::printf("player: %s published %llu\n", o.topic.c_str(), static_cast<unsigned long long>(o.published));
  std::printf("player: %llu messages%s\n", static_cast<unsigned long long>(total),
              damage.empty() ? "" : " (damaged file, valid part only)");
  std::fflush(stdout);
  return damage.empty() ? 0 : 3;
}

}  // namespace msl::recorder
