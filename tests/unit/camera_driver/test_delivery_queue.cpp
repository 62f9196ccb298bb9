// Injected delivery faults of the camera driver: what goes out, in which order, when.
#include <gtest/gtest.h>

#include <vector>

#include "msl/camera_driver/delivery_queue.hpp"

namespace cd = msl::camera_driver;
using msl::TimeNs;

namespace {

constexpr TimeNs kZero = 1'000'000'000'000;  // time zero on the wall clock
constexpr TimeNs kPeriod = 33'333'333;       // 30 fps
constexpr TimeNs kDelay = 5'000'000;         // stamp -> delivery

struct Delivered {
  TimeNs at;
  std::uint64_t index;
};

// Frames k = 0..n-1 stamped kZero + k * kPeriod, pushed at their read time and popped on a 1 ms clock.
std::vector<Delivered> run(const std::vector<std::string>& faults, int n,
                           cd::DeliveryCounters* counters = nullptr) {
  cd::DeliveryQueue q(msl::parse_fault_windows(faults, cd::delivery_fault_kinds()), kZero);
  std::vector<Delivered> out;
  int next = 0;
  for (TimeNs now = kZero; now < kZero + (n + 60) * kPeriod; now += 1'000'000) {
    while (next < n && kZero + next * kPeriod <= now) {
      cd::Frame f;
      f.stamp = kZero + next * kPeriod;
      f.index = static_cast<std::uint64_t>(next);
      const TimeNs due = f.stamp + kDelay;
      q.push(std::move(f), due);
      ++next;
    }
    cd::Frame f;
    while (q.pop_due(now, &f)) out.push_back({now, f.index});
  }
  EXPECT_TRUE(q.empty());
  if (counters) *counters = q.counters();
  return out;
}

std::vector<std::uint64_t> order(const std::vector<Delivered>& d) {
  std::vector<std::uint64_t> v;
  for (const auto& x : d) v.push_back(x.index);
  return v;
}

}  // namespace

TEST(DeliveryQueue, WithoutFaultsEveryFrameGoesOutOnceAtItsDueTime) {
  const auto d = run({}, 30);
  ASSERT_EQ(d.size(), 30u);
  for (std::size_t k = 0; k < d.size(); ++k) {
    EXPECT_EQ(d[k].index, k);
    EXPECT_LE(d[k].at - (kZero + static_cast<TimeNs>(k) * kPeriod + kDelay), 1'000'000);
  }
}

TEST(DeliveryQueue, DuplicateSendsEachFrameOfTheWindowTwice) {
  cd::DeliveryCounters c;
  const auto d = run({"duplicate 0.09 0.1"}, 12, &c);  // frames 3, 4, 5 (0.100, 0.133, 0.167 s)
  EXPECT_EQ(order(d), (std::vector<std::uint64_t>{0, 1, 2, 3, 3, 4, 4, 5, 5, 6, 7, 8, 9, 10, 11}));
  EXPECT_EQ(c.duplicated, 3u);
}

TEST(DeliveryQueue, ReorderDelaysEverySecondFramePastTheNext) {
  cd::DeliveryCounters c;
  const auto d = run({"reorder 0.09 0.2"}, 12, &c);  // frames 3..8
  EXPECT_EQ(order(d), (std::vector<std::uint64_t>{0, 1, 2, 4, 3, 6, 5, 8, 7, 9, 10, 11}));
  EXPECT_EQ(c.reordered, 3u);
}

TEST(DeliveryQueue, BurstHoldsTheWindowAndReleasesItAtTheBurstRateInOrder) {
  cd::DeliveryCounters c;
  const auto d = run({"burst 0.09 0.2 120"}, 15, &c);  // frames 3..8 held until 0.29 s
  EXPECT_EQ(order(d), (std::vector<std::uint64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14}));
  EXPECT_EQ(c.burst_held, 6u);
  EXPECT_GE(d[3].at, kZero + 290'000'000);
  for (int k = 4; k <= 8; ++k) EXPECT_NEAR(static_cast<double>(d[k].at - d[k - 1].at), 1e9 / 120, 1.1e6);
  // After the burst the stream is back on its own schedule.
  EXPECT_LE(d[12].at - (kZero + 12 * kPeriod + kDelay), 1'000'000);
}

TEST(DeliveryQueue, RateKeepsOneFrameInThreeAtTenFps) {
  cd::DeliveryCounters c;
  const auto d = run({"rate 0.09 0.5 10"}, 24, &c);  // frames 3..17 -> 3, 6, 9, 12, 15
  EXPECT_EQ(order(d), (std::vector<std::uint64_t>{0, 1, 2, 3, 6, 9, 12, 15, 18, 19, 20, 21, 22, 23}));
  EXPECT_EQ(c.withheld, 10u);
}
