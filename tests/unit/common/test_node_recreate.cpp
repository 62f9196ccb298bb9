// Real DDS in one process (domain 119): a node that re-creates its participant (what it does when a peer's
// DDS Security handshake is stuck, or a stream is) keeps its publishers and subscriptions working on the new
// participant; when a stream that was flowing gets a new writer that sends nothing, the node re-creates it.
// The drained callback of a node that takes two topics, also of samples that come while it takes them.
#include <gtest/gtest.h>
#include <msl_msgs/msg/BallStatePubSubTypes.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "msl/common/node.hpp"

namespace {

using msl::runtime::Node;
using msl::runtime::NodeOptions;

NodeOptions options_for(const std::string& name) {
  NodeOptions o;
  o.name = name;
  o.domain_id = 119;
  return o;
}

// Spins both nodes until `done` or `limit`; true when done.
bool spin_until(Node& a, Node& b, const std::function<bool()>& done,
                std::chrono::milliseconds limit = std::chrono::seconds(10)) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    a.spin_once(std::chrono::milliseconds(5));
    b.spin_once(std::chrono::milliseconds(5));
  }
  return done();
}

TEST(NodeRecreate, PublishersAndSubscriptionsSurviveANewParticipant) {
  Node sender(options_for("recreate_sender"));
  Node receiver(options_for("recreate_receiver"));
  const msl::Qos reliable{msl::Reliability::kReliable, msl::Durability::kVolatile, 10};
  auto pub = sender.create_publisher<msl_msgs::msg::BallStatePubSubType>("/test/recreate", reliable);
  std::vector<int> received;
  receiver.create_subscription<msl_msgs::msg::BallStatePubSubType>(
      "/test/recreate", reliable, [&](const msl_msgs::msg::BallState& m, const msl::runtime::SampleMeta&) {
        received.push_back(m.ball_id());
      });
  const auto send_until_received = [&](int id) {
    msl_msgs::msg::BallState m;
    m.ball_id(static_cast<std::uint8_t>(id));
    return spin_until(sender, receiver, [&] {
      if (pub->matched() > 0 && (received.empty() || received.back() != id)) pub->publish(m);
      return !received.empty() && received.back() == id;
    });
  };
  ASSERT_TRUE(send_until_received(1));
  const auto guid_before = sender.participant()->guid();
  receiver.recreate_participant();
  ASSERT_TRUE(send_until_received(2)) << "after the receiver re-created its participant";
  sender.recreate_participant();
  EXPECT_NE(sender.participant()->guid(), guid_before);
  ASSERT_TRUE(send_until_received(3)) << "after the sender re-created its participant";
  EXPECT_GE(pub->published(), 3u);
  EXPECT_EQ(pub->failed(), 0u);
}

// A writer killed with SIGKILL can leave Fast DDS shared memory stuck, so its respawn's samples never come.
// Stood in for by a new writer that sends nothing: the same signature (a stream that stopped, a new writer,
// silence), without the Fast DDS fault itself.
TEST(NodeRecreate, AStreamWhoseNewWriterSendsNothingRecreatesTheParticipantOnce) {
  NodeOptions receiver_options = options_for("stream_receiver");
  receiver_options.stream_timeout_s = 1.0;
  Node receiver(receiver_options);
  const msl::Qos reliable{msl::Reliability::kReliable, msl::Durability::kVolatile, 10};
  int received = 0;
  receiver.create_subscription<msl_msgs::msg::BallStatePubSubType>(
      "/test/stream", reliable,
      [&](const msl_msgs::msg::BallState&, const msl::runtime::SampleMeta&) { ++received; });
  const auto recreations = [&] { return receiver.diagnostics().counter("dds_participant_recreations"); };
  {
    Node first(options_for("stream_first_writer"));
    auto pub = first.create_publisher<msl_msgs::msg::BallStatePubSubType>("/test/stream", reliable);
    ASSERT_TRUE(spin_until(first, receiver, [&] {
      if (pub->matched() > 0) pub->publish(msl_msgs::msg::BallState{});
      return received >= 3;
    }));
  }
  // What the first writer still had in flight arrives now (a respawn takes longer than this).
  for (int i = 0; i < 30; ++i) receiver.spin_once(std::chrono::milliseconds(10));
  // A silent writer that matched while the stream was flowing would be no sign: this one comes after.
  Node second(options_for("stream_second_writer"));
  auto silent = second.create_publisher<msl_msgs::msg::BallStatePubSubType>("/test/stream", reliable);
  ASSERT_TRUE(spin_until(second, receiver, [&] { return silent->matched() > 0; }));
  EXPECT_EQ(recreations(), 0u);
  EXPECT_TRUE(spin_until(second, receiver, [&] { return recreations() == 1; }))
      << "no re-creation after the new writer's silence";
  // The re-created participant hears the writer as soon as it speaks, and does not re-create again.
  const int before = received;
  EXPECT_TRUE(spin_until(second, receiver, [&] {
    if (silent->matched() > 0) silent->publish(msl_msgs::msg::BallState{});
    return received > before;
  }));
  EXPECT_EQ(recreations(), 1u);
}

// A process msl-launch respawned (MSL_RESPAWN) joins a running system: a matched writer that sends it nothing
// is the stuck signature even before its first sample; a node started normally waits (start-up margins).
TEST(NodeRecreate, ARespawnedNodeRecreatesWhenAMatchedWriterSendsItNothing) {
  const msl::Qos reliable{msl::Reliability::kReliable, msl::Durability::kVolatile, 10};
  Node writer(options_for("respawn_writer"));
  auto silent = writer.create_publisher<msl_msgs::msg::BallStatePubSubType>("/test/respawn", reliable);
  for (const bool respawned : {false, true}) {
    if (respawned) ::setenv("MSL_RESPAWN", "1", 1);
    NodeOptions o = options_for(respawned ? "respawned_reader" : "first_reader");
    o.stream_timeout_s = 1.0;
    Node reader(o);
    if (respawned) ::unsetenv("MSL_RESPAWN");
    reader.create_subscription<msl_msgs::msg::BallStatePubSubType>(
        "/test/respawn", reliable, [](const msl_msgs::msg::BallState&, const msl::runtime::SampleMeta&) {});
    const auto recreations = [&] { return reader.diagnostics().counter("dds_participant_recreations"); };
    // The respawned reader re-creates 1 s after it matched, and matching can take seconds on a loaded
    // machine (two sanitizer tests at once): it gets 10 s, and ends the wait as soon as it re-creates.
    const auto start = std::chrono::steady_clock::now();
    const auto window = std::chrono::seconds(respawned ? 10 : 3);
    spin_until(writer, reader,
               [&] { return recreations() > 0 || std::chrono::steady_clock::now() - start > window; });
    EXPECT_EQ(recreations(), respawned ? 1u : 0u) << (respawned ? "respawned" : "first start");
  }
}

// A sender with topics a and b, and a receiver that takes a, then b (counting each; b's samples also go to
// on_b) and records the counts at each drained callback.
struct TwoTopics {
  using Message = msl_msgs::msg::BallState;
  TwoTopics(const std::string& prefix, std::function<void(TwoTopics&)> on_b = {})
      : sender(options_for(prefix + "_sender")), receiver(options_for(prefix + "_receiver")) {
    const msl::Qos qos{msl::Reliability::kReliable, msl::Durability::kVolatile, 50};
    const std::string topic_a = "/test/" + prefix + "_a", topic_b = "/test/" + prefix + "_b";
    a = sender.create_publisher<msl_msgs::msg::BallStatePubSubType>(topic_a, qos);
    b = sender.create_publisher<msl_msgs::msg::BallStatePubSubType>(topic_b, qos);
    receiver.create_subscription<msl_msgs::msg::BallStatePubSubType>(
        topic_a, qos, [this](const Message&, const msl::runtime::SampleMeta&) { ++taken_a; });
    receiver.create_subscription<msl_msgs::msg::BallStatePubSubType>(
        topic_b, qos, [this, on_b](const Message&, const msl::runtime::SampleMeta&) {
          ++taken_b;
          if (on_b) on_b(*this);
        });
    receiver.set_drained_callback([this] { at_drained.emplace_back(taken_a, taken_b); });
  }
  Node sender, receiver;
  std::shared_ptr<msl::runtime::Publisher<msl_msgs::msg::BallStatePubSubType>> a, b;
  int taken_a = 0, taken_b = 0;
  std::vector<std::pair<int, int>> at_drained;  // (taken_a, taken_b) seen by each drained callback
};

// GIVEN samples of two topics waiting in a node's readers (sent while it did not spin)
// WHEN it spins
// THEN its drained callback runs once both backlogs were taken, and not on a wake-up that took nothing.
TEST(NodeSpin, TheDrainedCallbackRunsOnceEveryReaderWasTaken) {
  TwoTopics t("spin");
  spin_until(t.sender, t.receiver, [&] { return t.a->matched() > 0 && t.b->matched() > 0; });
  ASSERT_GT(t.a->matched(), 0u);
  ASSERT_GT(t.b->matched(), 0u);
  for (int i = 0; i < 20; ++i) {
    TwoTopics::Message m;
    t.a->publish(m);
    t.b->publish(m);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // both backlogs are in the readers
  t.receiver.spin_once(std::chrono::milliseconds(100));
  ASSERT_EQ(t.at_drained.size(), 1u);
  EXPECT_EQ(t.at_drained[0], std::make_pair(20, 20));
  t.receiver.spin_once(std::chrono::milliseconds(20));  // nothing new
  EXPECT_EQ(t.at_drained.size(), 1u);
}

// GIVEN a node that takes topic a, then topic b, and samples of a that arrive while b's backlog is taken (the
// node descheduled between two readers)
// WHEN it spins once
// THEN its drained callback runs after those were taken too, not with a behind b until the next wake-up (the
// nav fuser then rejected a's samples as out of order: 18 wheel intervals after a 0.2 s stall).
TEST(NodeSpin, ASampleThatArrivesAfterItsReadersTurnIsTakenBeforeTheDrainedCallback) {
  bool backlog = false, sent_late = false;
  TwoTopics t("late", [&](TwoTopics& self) {
    if (!backlog || sent_late) return;  // the first sample of b's backlog
    sent_late = true;
    for (int i = 0; i < 5; ++i) self.a->publish(TwoTopics::Message{});
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // they reach a's reader
  });
  TwoTopics::Message m;
  // Matched once a sample of each has come through.
  ASSERT_TRUE(spin_until(t.sender, t.receiver, [&] {
    if (t.taken_a == 0) t.a->publish(m);
    if (t.taken_b == 0) t.b->publish(m);
    return t.taken_a > 0 && t.taken_b > 0;
  }));
  spin_until(
      t.sender, t.receiver, [] { return false; }, std::chrono::milliseconds(300));
  const int a0 = t.taken_a, b0 = t.taken_b;
  t.at_drained.clear();
  backlog = true;
  for (int i = 0; i < 10; ++i) t.a->publish(m);
  for (int i = 0; i < 10; ++i) t.b->publish(m);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // both backlogs are in the readers
  t.receiver.spin_once(std::chrono::milliseconds(100));
  ASSERT_TRUE(sent_late);
  ASSERT_EQ(t.at_drained.size(), 1u);
  EXPECT_EQ(t.at_drained[0], std::make_pair(a0 + 15, b0 + 10));
}

}  // namespace
