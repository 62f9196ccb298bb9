// Poses (paper eq. 1-2) and PoseHistory interpolation / rejection.
#include <cmath>

#include <gtest/gtest.h>

#include <limits>

#include "msl/geometry/pose.hpp"
#include "msl/geometry/pose_history.hpp"

namespace msl::geometry {
namespace {

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

TEST(Pose, CameraPoseFollowsPaperEquations1And2) {
  // GIVEN robot at (1, 2, 0.3 rad), kicker at 0.5 rad, camera 0.2 m forward / 0.1 m left / 0.6 m up in
  // kicker.
  const PlanarPose robot{1.0, 2.0, 0.3};
  const Pose3 t_kc(optical_rotation(0.0, 0.0), Eigen::Vector3d(0.2, 0.1, 0.6));
  // WHEN composing the chain
  const Pose3 cam = camera_pose_in_world(robot, 0.5, t_kc);
  // THEN theta_cam = theta_kicker + theta_robot and P_cam = P_robot + R(theta_cam) P_camkicker.
  const double theta = 0.8;
  const Eigen::Vector3d expected =
      Eigen::Vector3d(1.0, 2.0, 0.0) + Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) * t_kc.translation;
  EXPECT_NEAR((cam.translation - expected).norm(), 0.0, 1e-12);
  // Optical axis (z) points along the kicker heading, optical y (down) along world -z.
  const Eigen::Vector3d axis = cam.rotate(Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(std::atan2(axis.y(), axis.x()), theta, 1e-12);
  EXPECT_NEAR((cam.rotate(Eigen::Vector3d::UnitY()) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
}

TEST(Pose, PitchUpRaisesTheOpticalAxis) {
  const Eigen::Quaterniond q = optical_rotation(0.0, 0.2);
  const Eigen::Vector3d axis = q * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::asin(axis.z()), 0.2, 1e-12);
}

TEST(Pose, InverseAndCompose) {
  const Pose3 a(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())),
                Eigen::Vector3d(1, -2, 3));
  const Pose3 i = a * a.inverse();
  EXPECT_NEAR(i.translation.norm(), 0.0, 1e-12);
  EXPECT_NEAR(i.rotation.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
}

TEST(PoseHistory, InterpolatesPositionLinearlyAndRotationBySlerp) {
  PoseHistory h(PoseHistoryParams{16, 0.1, 0.02});
  ASSERT_EQ(h.insert(1'000'000'000, Pose3(yaw_rotation(0.0), Eigen::Vector3d(0, 0, 0))),
            PoseInsertStatus::kAccepted);
  ASSERT_EQ(h.insert(1'050'000'000, Pose3(yaw_rotation(0.4), Eigen::Vector3d(1, 0, 0))),
            PoseInsertStatus::kAccepted);
  const auto p = h.lookup(1'012'500'000);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->translation.x(), 0.25, 1e-12);
  EXPECT_NEAR(yaw_of(p->rotation), 0.1, 1e-12);
  // Exact sample.
  EXPECT_NEAR(yaw_of(h.lookup(1'050'000'000)->rotation), 0.4, 1e-12);
  // Extrapolation within 20 ms with the same rates, beyond: none.
  const auto e = h.lookup(1'060'000'000);
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(e->translation.x(), 1.2, 1e-9);
  EXPECT_NEAR(yaw_of(e->rotation), 0.48, 1e-9);
  EXPECT_EQ(h.lookup_with_status(1'080'000'000).status, PoseLookupStatus::kTooNew);
  EXPECT_EQ(h.lookup_with_status(900'000'000).status, PoseLookupStatus::kTooOld);
}

TEST(PoseHistory, SlerpTakesTheShortestPathAcrossPi) {
  PoseHistory h;
  h.insert(0, Pose3(yaw_rotation(3.0), Eigen::Vector3d::Zero()));
  h.insert(10'000'000, Pose3(yaw_rotation(-3.0), Eigen::Vector3d::Zero()));
  const auto p = h.lookup(5'000'000);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(std::abs(yaw_of(p->rotation)), M_PI, 1e-9);
}

TEST(PoseHistory, GapTooLargeGivesNoPose) {
  PoseHistory h(PoseHistoryParams{16, 0.1, 0.02});
  h.insert(0, Pose3());
  h.insert(200'000'000, Pose3());
  EXPECT_EQ(h.lookup_with_status(100'000'000).status, PoseLookupStatus::kGapTooLarge);
  EXPECT_FALSE(h.lookup(100'000'000).has_value());
  EXPECT_FALSE(PoseHistory().lookup(0).has_value());
}

TEST(PoseHistory, RejectsOutOfOrderAndNonFiniteAndEvictsOldest) {
  PoseHistory h(PoseHistoryParams{3, 0.1, 0.02});
  EXPECT_EQ(h.insert(10, Pose3()), PoseInsertStatus::kAccepted);
  EXPECT_EQ(h.insert(10, Pose3()), PoseInsertStatus::kOutOfOrder);
  EXPECT_EQ(h.insert(5, Pose3()), PoseInsertStatus::kOutOfOrder);
  EXPECT_EQ(h.insert(20, Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(NAN, 0, 0))),
            PoseInsertStatus::kNonFinite);
  Pose3 bad;
  bad.rotation.coeffs() << 0, 0, 0, 2;  // not unit
  EXPECT_EQ(h.insert(20, bad), PoseInsertStatus::kNonFinite);
  for (TimeNs t = 20; t <= 50; t += 10) EXPECT_EQ(h.insert(t, Pose3()), PoseInsertStatus::kAccepted);
  EXPECT_EQ(h.size(), 3u);
  EXPECT_EQ(*h.oldest_stamp(), 30);
  EXPECT_EQ(h.counters().accepted, 5u);
  EXPECT_EQ(h.counters().rejected_out_of_order, 2u);
  EXPECT_EQ(h.counters().rejected_non_finite, 2u);
  EXPECT_EQ(h.counters().evicted, 2u);
}

// Found by fuzz_nav_fuser: a lookup near INT64_MIN overflowed the stamp difference (UB).
TEST(PoseHistory, StampsBeyondAnyRosTimeAreRejectedAndNeverOverflow) {
  PoseHistory h;
  EXPECT_EQ(h.insert(std::numeric_limits<TimeNs>::max(), Pose3()), PoseInsertStatus::kNonFinite);
  EXPECT_EQ(h.insert(1'700'000'000'000'000'000, Pose3()), PoseInsertStatus::kAccepted);
  EXPECT_EQ(h.lookup_with_status(std::numeric_limits<TimeNs>::min()).status, PoseLookupStatus::kTooOld);
  EXPECT_EQ(h.lookup_with_status(std::numeric_limits<TimeNs>::max()).status, PoseLookupStatus::kTooNew);
  EXPECT_EQ(h.insert(1'700'000'000'010'000'000, Pose3()), PoseInsertStatus::kAccepted);
  EXPECT_FALSE(h.lookup(-kMaxStampNs - 1));
  EXPECT_EQ(h.counters().rejected_non_finite, 1u);
  // The extremes a ROS 2 Time carries (int32 seconds) are inside the range.
  EXPECT_TRUE(stamp_in_range(std::int64_t{2147483647} * kNsPerSecond + 999'999'999));
  EXPECT_TRUE(stamp_in_range(std::int64_t{-2147483648} * kNsPerSecond));
}

}  // namespace
}  // namespace msl::geometry
