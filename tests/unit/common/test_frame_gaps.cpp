// Frames missing from a stream of stamps, as the detector and the estimator count them.
#include <gtest/gtest.h>

#include "msl/common/frame_gaps.hpp"

using msl::TimeNs;

namespace {
constexpr TimeNs kPeriod = 33'333'333;
}

TEST(FrameGapCounter, CountsTheFramesOfEachGap) {
  msl::FrameGapCounter gaps;
  TimeNs t = 1'000'000'000;
  for (int k = 0; k < 10; ++k) EXPECT_EQ(gaps.add(t += kPeriod), 0u);
  EXPECT_EQ(gaps.add(t += 2 * kPeriod), 1u);
  EXPECT_EQ(gaps.add(t += 5 * kPeriod + 1'000'000), 4u);  // stamp jitter does not change the count
  EXPECT_EQ(gaps.add(t += kPeriod), 0u);
  EXPECT_EQ(gaps.missed(), 5u);
}

TEST(FrameGapCounter, RepeatsAndOlderStampsAreNoGap) {
  msl::FrameGapCounter gaps;
  TimeNs t = 0;
  for (int k = 0; k < 5; ++k) gaps.add(t += kPeriod);
  EXPECT_EQ(gaps.add(t), 0u);            // duplicate
  EXPECT_EQ(gaps.add(t - kPeriod), 0u);  // out of order
  EXPECT_EQ(gaps.add(t += kPeriod), 0u);
  EXPECT_EQ(gaps.missed(), 0u);
}

TEST(FrameGapCounter, AStreamThatSettlesAtALowerRateStopsCounting) {
  msl::FrameGapCounter gaps;
  TimeNs t = 0;
  for (int k = 0; k < 5; ++k) gaps.add(t += kPeriod);
  std::uint64_t first_second = 0;
  for (int k = 0; k < 10; ++k) first_second += gaps.add(t += 3 * kPeriod);  // 10 fps
  EXPECT_EQ(first_second, 20u);
  for (int k = 0; k < 40; ++k) gaps.add(t += 3 * kPeriod);
  EXPECT_EQ(gaps.add(t += 3 * kPeriod), 0u);
}

TEST(FrameGapCounter, ARestartAfterTenSecondsIsNoGap) {
  msl::FrameGapCounter gaps;
  TimeNs t = 0;
  for (int k = 0; k < 5; ++k) gaps.add(t += kPeriod);
  EXPECT_EQ(gaps.add(t += 20 * msl::kNsPerSecond), 0u);
  EXPECT_EQ(gaps.add(t += kPeriod), 0u);
}
