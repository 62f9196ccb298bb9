// Real DDS in one process (domain 89): the drained callback of a node that takes two topics.
#include <gtest/gtest.h>
#include <msl_msgs/msg/BallStatePubSubTypes.h>

#include <chrono>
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
  o.domain_id = 89;
  return o;
}

// GIVEN samples of two topics waiting in a node's readers (sent while it did not spin)
// WHEN it spins
// THEN its drained callback runs once both backlogs were taken, and not on a wake-up that took nothing.
TEST(NodeSpin, TheDrainedCallbackRunsOnceEveryReaderWasTaken) {
  Node sender(options_for("spin_sender"));
  Node receiver(options_for("spin_receiver"));
  const msl::Qos qos{msl::Reliability::kReliable, msl::Durability::kVolatile, 50};
  auto a = sender.create_publisher<msl_msgs::msg::BallStatePubSubType>("/test/spin_a", qos);
  auto b = sender.create_publisher<msl_msgs::msg::BallStatePubSubType>("/test/spin_b", qos);
  int taken_a = 0, taken_b = 0;
  std::vector<std::pair<int, int>> at_drained;  // (taken_a, taken_b) seen by each drained callback
  receiver.create_subscription<msl_msgs::msg::BallStatePubSubType>(
      "/test/spin_a", qos,
      [&](const msl_msgs::msg::BallState&, const msl::runtime::SampleMeta&) { ++taken_a; });
  receiver.create_subscription<msl_msgs::msg::BallStatePubSubType>(
      "/test/spin_b", qos,
      [&](const msl_msgs::msg::BallState&, const msl::runtime::SampleMeta&) { ++taken_b; });
  receiver.set_drained_callback([&] { at_drained.emplace_back(taken_a, taken_b); });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((a->matched() == 0 || b->matched() == 0) && std::chrono::steady_clock::now() < deadline) {
    sender.spin_once(std::chrono::milliseconds(5));
    receiver.spin_once(std::chrono::milliseconds(5));
  }
  ASSERT_GT(a->matched(), 0u);
  ASSERT_GT(b->matched(), 0u);
  for (int i = 0; i < 20; ++i) {
    msl_msgs::msg::BallState m;
    a->publish(m);
    b->publish(m);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // both backlogs are in the readers
  receiver.spin_once(std::chrono::milliseconds(100));
  ASSERT_EQ(at_drained.size(), 1u);
  EXPECT_EQ(at_drained[0], std::make_pair(20, 20));
  receiver.spin_once(std::chrono::milliseconds(20));  // nothing new
  EXPECT_EQ(at_drained.size(), 1u);
}

}  // namespace
