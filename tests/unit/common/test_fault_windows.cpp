// The `faults` parameter of robot_sim and camera_driver: entries, errors, lookups.
#include <gtest/gtest.h>

#include "msl/common/fault_windows.hpp"

namespace {
const std::vector<std::string> kKinds{"stall", "jump"};

std::string error_of(const std::string& spec) {
  try {
    msl::parse_fault_windows({"stall 1 1", spec}, kKinds);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(FaultWindows, BadEntriesNameTheEntryAndTheProblem) {
  EXPECT_EQ(error_of("freeze 1 1"),
            "key 'faults': entry 1 'freeze 1 1': unknown kind 'freeze' (one of stall, jump)");
  EXPECT_EQ(error_of("jump 1"), "key 'faults': entry 1 'jump 1': expected 'KIND START_S DURATION_S [VALUE]'");
  EXPECT_EQ(error_of("jump 1 0 2"),
            "key 'faults': entry 1 'jump 1 0 2': START_S must be >= 0 and DURATION_S > 0 (finite seconds)");
  EXPECT_EQ(error_of("jump -1 1"),
            "key 'faults': entry 1 'jump -1 1': START_S must be >= 0 and DURATION_S > 0 (finite seconds)");
  EXPECT_EQ(error_of("jump nan 1"),
            "key 'faults': entry 1 'jump nan 1': expected 'KIND START_S DURATION_S [VALUE]'");
  EXPECT_EQ(error_of("jump 1 1 far"), "key 'faults': entry 1 'jump 1 1 far': VALUE is not a number");
  EXPECT_EQ(error_of("jump 1 1 2 x"), "key 'faults': entry 1 'jump 1 1 2 x': unexpected 'x'");
  EXPECT_EQ(error_of("jump 1 1 2"), "no error");
}

TEST(FaultWindows, WindowsAreHalfOpenOnTheScenarioTimeline) {
  const auto w = msl::parse_fault_windows({"stall 1.5 0.25", "jump 2 1 -0.5"}, kKinds);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].start, 1'500'000'000);
  EXPECT_EQ(w[0].end, 1'750'000'000);
  EXPECT_EQ(w[0].value, 0.0);
  EXPECT_EQ(w[1].value, -0.5);
  EXPECT_EQ(msl::active_fault(w, "stall", 1'499'999'999), nullptr);
  EXPECT_EQ(msl::active_fault(w, "stall", 1'500'000'000), &w[0]);
  EXPECT_EQ(msl::active_fault(w, "stall", 1'750'000'000), nullptr);
  EXPECT_EQ(msl::active_fault(w, "jump", 1'600'000'000), nullptr);
  EXPECT_EQ(msl::active_fault(w, "jump", 2'999'999'999), &w[1]);
}
