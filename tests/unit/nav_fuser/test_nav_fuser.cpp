// Nav fuser core tests. The drives come from robot_sim's DriveSimulator + SensorSimulator with stated seeds:
// example_drive_profile() is 60 s of straights, arcs, spins in place and reversing (about 45 m), kicker
// turning. IMU: ADIS16448-like noise (gyro 1.7e-4 rad/s/sqrt(Hz), bias random walk 2e-5 rad/s^2/sqrt(Hz)),
// constant gyro z bias 0.01 rad/s (0.57 deg/s); encoders 4096 ticks/rev with 2e-4 rad angle noise; joints 100
// Hz, IMU 200 Hz.
#include <gtest/gtest.h>

#include <cstdio>

#include "drive_run.hpp"
#include "msl/geometry/pose.hpp"
#include "msl/nav_fuser/nav_fuser.hpp"

#include <limits>

namespace msl::nav_fuser {
namespace {

using test::params_for;
using test::run_drive;
using test::RunStats;

robot_sim::SensorParams noisy_sensors(std::uint32_t seed) {
  robot_sim::SensorParams s;
  s.seed = seed;
  s.gyro_bias_radps = Eigen::Vector3d(0.004, -0.003, 0.01);
  s.gyro_bias_random_walk = 2e-5;
  s.wheel_angle_noise_rad = 2e-4;
  s.accel_bias_mps2 = Eigen::Vector3d(0.05, -0.03, 0.02);
  return s;
}

void print(const char* name, const RunStats& r) {
  std::printf(
      "[%s] distance %.2f m, heading err max %.3f deg final %.3f deg, position err max %.3f m final %.3f m "
      "(%.2f %% of distance), bias true %.5f est %.5f rad/s (%.1f %%), wheel gated %llu, gyro gated %llu, "
      "mean NIS wheel %.2f gyro %.2f\n",
      name, r.distance_m, r.max_heading_error_deg, r.final_heading_error_deg, r.max_position_error_m,
      r.final_position_error_m, 100.0 * r.final_position_error_m / r.distance_m, r.true_bias_radps,
      r.estimated_bias_radps,
      100.0 * std::abs(r.estimated_bias_radps - r.true_bias_radps) / std::abs(r.true_bias_radps),
      static_cast<unsigned long long>(r.diagnostics.wheel_gated),
      static_cast<unsigned long long>(r.diagnostics.gyro_gated),
      r.diagnostics.wheel_nis_sum / std::max<double>(1, r.diagnostics.joints_fused),
      r.diagnostics.gyro_nis_sum / std::max<double>(1, r.diagnostics.imu_fused));
}

TEST(WheelOdometry, SpeedAndYawRateFromIncrements) {
  WheelParams w;
  w.radius_m = 0.05;
  w.separation_m = 0.4;
  // Both wheels 0.2 rad in 10 ms: 1 m/s straight.
  WheelOdometry o = wheel_odometry(w, 0.2, 0.2, 0.01);
  EXPECT_NEAR(o.z(0), 1.0, 1e-12);
  EXPECT_NEAR(o.z(1), 0.0, 1e-12);
  // Opposite: spin in place at r * 2 * 0.1 / (b * dt) = 2.5 rad/s.
  o = wheel_odometry(w, -0.1, 0.1, 0.01);
  EXPECT_NEAR(o.z(0), 0.0, 1e-12);
  EXPECT_NEAR(o.z(1), 2.5, 1e-12);
  // Quantisation only: var(v) = r^2 / (4 dt^2) * 2 q^2 / 6.
  w.angle_noise_rad = 0.0;
  w.slip_noise_fraction = 0.0;
  w.yaw_rate_scale_sigma = 0.0;
  o = wheel_odometry(w, 0.0, 0.0, 0.01);
  const double q = 2 * M_PI / 4096;
  EXPECT_NEAR(o.R(0, 0), 0.05 * 0.05 / (4 * 1e-4) * 2 * q * q / 6, 1e-15);
  EXPECT_NEAR(o.R(0, 1), 0.0, 1e-15);
}

TEST(NavFuserParams, DefaultCameraMountMatchesGeometry) {
  const geometry::Pose3 T = pose_from_row_major(CameraParams{}.T_kicker_camera);
  // The default robot's mount (config/robots/default.yaml): 0.2 m forward, 0.7 m up, pitched up 12 deg.
  const Eigen::Quaterniond q = geometry::optical_rotation(0.0, 12.0 * M_PI / 180.0);
  EXPECT_LT(T.rotation.angularDistance(q), 1e-12);
  EXPECT_TRUE(T.translation.isApprox(Eigen::Vector3d(0.2, 0.0, 0.7)));
}

// GIVEN 60 s drives with gyro bias and noise (three seeds)
// WHEN fused
// THEN heading error <= 1 deg at every output, position error <= 2 % of the distance travelled, gyro z bias
// within 20 %.
TEST(NavFuserDrive, SixtySecondsWithBiasAndNoise) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const robot_sim::DriveProfile profile = robot_sim::example_drive_profile();
    const robot_sim::SensorParams sensors = noisy_sensors(seed);
    const RunStats r = run_drive(profile, sensors, params_for(profile, sensors), 60.0);
    print(("seed " + std::to_string(seed)).c_str(), r);
    EXPECT_GT(r.distance_m, 30.0);
    EXPECT_GT(r.outputs, 11990u);
    EXPECT_LE(r.max_heading_error_deg, 1.0);
    EXPECT_LE(r.final_position_error_m, 0.02 * r.distance_m);
    EXPECT_LE(r.max_position_error_m, 0.02 * r.distance_m);
    EXPECT_LE(std::abs(r.estimated_bias_radps - r.true_bias_radps), 0.2 * std::abs(r.true_bias_radps));
    EXPECT_EQ(r.diagnostics.rejected_out_of_order + r.diagnostics.rejected_stale +
                  r.diagnostics.rejected_non_finite,
              0u);
  }
}

// GIVEN a keeper that turns once and then stands still for 10 minutes, with the gyro bias drifting
// WHEN fused with the standstill update (wheels within a tick for wheels.rest_window_s), and without it
// THEN standing still holds the heading (the wheels say it does not turn) where the gyro alone lets it drift
// with its bias error (the soak saw 9.6 mrad in 30 minutes); the bias is learnt meanwhile. Measured: 0.0006
// deg of drift over the 590 s with the rest update, 0.068 deg without.
TEST(NavFuserDrive, StandingStillHoldsTheHeading) {
  robot_sim::DriveProfile profile;
  profile.segments = {{1.0, 0.0, 1.0, 0.0}, {600.0, 0.0, 0.0, 0.0}};
  robot_sim::SensorParams sensors = noisy_sensors(7);
  sensors.gyro_bias_random_walk = 2e-4;  // 10x the default: a cheap IMU warming up
  NavFuserParams params = params_for(profile, sensors);
  // The same seed gives the same first 10 s: the drift is the heading error's change over the stand.
  const auto drift_deg = [&](const NavFuserParams& p, RunStats* end) {
    const RunStats start = run_drive(profile, sensors, p, 11.0);
    *end = run_drive(profile, sensors, p, 601.0);
    return std::abs(end->final_heading_error_deg - start.final_heading_error_deg);
  };
  RunStats with_rest, without;
  const double drift_with = drift_deg(params, &with_rest);
  params.wheels.rest_window_s = 0.0;
  const double drift_without = drift_deg(params, &without);
  print("standing still", with_rest);
  print("standing still, no rest update", without);
  std::printf("heading drift over 590 s standing: %.4f deg with the rest update, %.4f deg without\n",
              drift_with, drift_without);
  EXPECT_GT(with_rest.diagnostics.wheel_at_rest, 59000u);  // 100 Hz joints for 600 s, less the window
  EXPECT_EQ(without.diagnostics.wheel_at_rest, 0u);
  EXPECT_LE(drift_with, 0.005);
  EXPECT_GT(drift_without, 5.0 * drift_with);
  // The bias walks 5e-3 rad/s over the stand; the estimate follows within 1e-3 (release 1.2e-4, sanitizer
  // build 4.8e-4: the drive's floating point differs between builds).
  EXPECT_LE(std::abs(with_rest.estimated_bias_radps - with_rest.true_bias_radps), 1e-3);
}

// GIVEN the same drive with wheels 0.3 % larger than calibrated and a 0.5 % wheel separation error
// THEN the errors stay inside the same bounds (calibration errors are the real error source of odometry).
TEST(NavFuserDrive, SmallCalibrationErrors) {
  robot_sim::DriveProfile profile = robot_sim::example_drive_profile();
  profile.wheel_radius_m = 0.05 * 1.003;
  profile.wheel_separation_m = 0.40 * 1.005;
  const robot_sim::SensorParams sensors = noisy_sensors(4);
  const RunStats r = run_drive(profile, sensors, params_for(profile, sensors), 60.0);
  print("calibration error", r);
  EXPECT_LE(r.max_heading_error_deg, 1.0);
  EXPECT_LE(r.final_position_error_m, 0.02 * r.distance_m);
  EXPECT_LE(std::abs(r.estimated_bias_radps - r.true_bias_radps), 0.2 * std::abs(r.true_bias_radps));
}

// GIVEN wheel slip (a wheel spinning faster than the ground moves) three times during the drive
// WHEN fused with the gate, and with the gate disabled
// THEN the gate rejects the slipping samples and the errors stay in bounds; without it the heading is lost.
TEST(NavFuserDrive, WheelSlipIsRejected) {
  const robot_sim::DriveProfile profile = robot_sim::example_drive_profile();
  robot_sim::SensorParams sensors = noisy_sensors(5);
  sensors.slips = {{10.0, 0.3, true, 20.0}, {27.0, 0.5, false, 8.0}, {45.0, 0.4, true, 5.0}};
  const std::uint64_t slipping_samples = 30 + 50 + 40;
  const NavFuserParams params = params_for(profile, sensors);
  const RunStats gated = run_drive(profile, sensors, params, 60.0);
  NavFuserParams ungated_params = params;
  ungated_params.gating.wheel_chi2 = 1e30;
  const RunStats ungated = run_drive(profile, sensors, ungated_params, 60.0);
  print("slip, gated", gated);
  print("slip, ungated", ungated);
  EXPECT_GE(gated.diagnostics.wheel_gated, slipping_samples - 5);
  EXPECT_LE(gated.diagnostics.wheel_gated, slipping_samples + 20);
  EXPECT_EQ(gated.diagnostics.wheel_forced, 0u);
  EXPECT_LE(gated.max_heading_error_deg, 1.0);
  EXPECT_LE(gated.final_position_error_m, 0.02 * gated.distance_m);
  EXPECT_LE(std::abs(gated.estimated_bias_radps - gated.true_bias_radps),
            0.2 * std::abs(gated.true_bias_radps));
  EXPECT_GT(ungated.max_heading_error_deg, 3.0 * gated.max_heading_error_deg);
}

// GIVEN a drive where NaN, duplicate, out-of-order, stale and time-jumped samples are injected
// THEN every one is dropped and counted, and the estimate is bit-identical to the clean run.
TEST(NavFuserInput, BadSamplesAreDroppedAndCounted) {
  const robot_sim::DriveProfile profile = robot_sim::example_drive_profile();
  const robot_sim::SensorParams sensors = noisy_sensors(6);
  const NavFuserParams params = params_for(profile, sensors);
  const RunStats clean = run_drive(profile, sensors, params, 20.0);
  int chunk = 0;
  const auto tamper = [&](robot_sim::SensorBatch& b) {
    ++chunk;
    if (b.imu.empty() || b.joints.empty()) return;
    if (chunk % 100 == 10) {  // NaN gyro and NaN wheel
      robot_sim::ImuReading m = b.imu.back();
      m.t += 1;
      m.gyro_radps.z() = std::nan("");
      b.imu.push_back(m);
      robot_sim::JointReading j = b.joints.back();
      j.t += 1;
      j.left_wheel_rad = std::numeric_limits<double>::infinity();
      b.joints.push_back(j);
    }
    if (chunk % 100 == 20) b.imu.push_back(b.imu.back());  // duplicate stamp
    if (chunk % 100 == 30) {                               // older than the previous sample of its stream
      robot_sim::ImuReading m = b.imu.back();
      m.t -= 3'000'000;
      b.imu.push_back(m);
    }
    if (chunk % 100 == 40) {  // stale: 2 s old
      robot_sim::JointReading j = b.joints.back();
      j.t -= 2'000'000'000;
      b.joints.push_back(j);
    }
    if (chunk % 100 == 50) {  // 1 h in the future
      robot_sim::ImuReading m = b.imu.back();
      m.t += 3'600'000'000'000;
      m.gyro_radps.z() = 5.0;
      b.imu.push_back(m);
    }
  };
  const RunStats dirty = run_drive(profile, sensors, params, 20.0, tamper);
  const NavDiagnostics& d = dirty.diagnostics;
  std::printf("dropped: non-finite %llu, out-of-order %llu, stale %llu, time jump %llu\n",
              static_cast<unsigned long long>(d.rejected_non_finite),
              static_cast<unsigned long long>(d.rejected_out_of_order),
              static_cast<unsigned long long>(d.rejected_stale),
              static_cast<unsigned long long>(d.rejected_time_jump));
  EXPECT_EQ(d.rejected_non_finite, 2u * 20);
  EXPECT_EQ(d.rejected_out_of_order, 2u * 20);
  EXPECT_EQ(d.rejected_stale, 20u);
  EXPECT_EQ(d.rejected_time_jump, 20u);
  EXPECT_EQ(d.timeline_resets, 0u);
  EXPECT_EQ(dirty.outputs, clean.outputs);
  EXPECT_EQ(dirty.final_state, clean.final_state);
}

// GIVEN joint samples delivered 10 ms late relative to the IMU (two topics, two DDS readers)
// THEN the fusion buffer restores stamp order: same estimate as in-order delivery, nothing dropped.
TEST(NavFuserInput, CrossStreamReorderingWithinTheFusionDelay) {
  const robot_sim::DriveProfile profile = robot_sim::example_drive_profile();
  const robot_sim::SensorParams sensors = noisy_sensors(7);
  const NavFuserParams params = params_for(profile, sensors);
  const RunStats in_order = run_drive(profile, sensors, params, 10.0);
  std::vector<robot_sim::JointReading> held;
  const auto delay_joints = [&](robot_sim::SensorBatch& b) {
    std::swap(held, b.joints);
    if (!b.imu.empty() && b.imu.back().t >= from_seconds(10.0)) {  // last chunk: deliver what is held
      b.joints.insert(b.joints.end(), held.begin(), held.end());
      held.clear();
    }
  };
  const RunStats late = run_drive(profile, sensors, params, 10.0, delay_joints);
  EXPECT_EQ(late.diagnostics.rejected_out_of_order, 0u);
  EXPECT_EQ(late.final_state, in_order.final_state);
}

// GIVEN joints at 100 Hz and IMU at 200 Hz arriving in time order THEN each IMU sample is fused as soon as a
// joint sample at or after its stamp has arrived (no reorder-window lag), and only then.
TEST(NavFuserInput, FusedOnceBothStreamsReachTheStamp) {
  NavFuser fuser(NavFuserParams{});
  std::vector<NavOutput> out;
  const TimeNs ms = 1'000'000;
  for (int k = 0; k <= 20; ++k) {
    const TimeNs t = k * 5 * ms;
    if (k % 2 == 0) fuser.add_joints(JointSample{t, 0.0, 0.0, 0.0});
    fuser.add_imu(ImuSample{t, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)});
    fuser.process(&out);
    // Joints lead at even k (the IMU at t is fused with them); at odd k the IMU waits for the next joint.
    ASSERT_FALSE(out.empty()) << "k " << k;
    EXPECT_EQ(out.back().stamp, k % 2 == 0 ? t : t - 5 * ms) << "k " << k;
  }
}

// GIVEN a stream that moves to a new timeline (e.g. a dataset loop restarting 100 s later)
// THEN after input.time_jump_accept_count samples the fuser follows it and keeps producing outputs.
TEST(NavFuserInput, PersistentTimeJumpStartsANewTimeline) {
  NavFuser fuser;
  std::vector<NavOutput> out;
  for (int k = 0; k < 100; ++k) {
    fuser.add_joints(JointSample{k * 10'000'000LL, 0.0, 0.0, 0.0});
    fuser.add_imu(ImuSample{k * 10'000'000LL, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)});
  }
  fuser.process(&out);
  const std::size_t before = out.size();
  const TimeNs t0 = 100'000'000'000LL;
  for (int k = 0; k < 50; ++k) {
    fuser.add_joints(JointSample{t0 + k * 10'000'000LL, 0.0, 0.0, 0.0});
    fuser.add_imu(ImuSample{t0 + k * 10'000'000LL, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)});
  }
  fuser.process(&out);
  EXPECT_EQ(fuser.diagnostics().timeline_resets, 1u);
  EXPECT_GT(out.size(), before + 40);
  EXPECT_GE(out.back().stamp, t0);
}

// GIVEN the drive and a 30 fps camera on the kicker
// WHEN the camera pose is looked up at image stamps (between IMU samples)
// THEN it matches the true camera pose (eq. 1-2) within the pose accuracy, and the history covers the last 2
// s.
// GIVEN a robot spinning up in place to 1.2 rad/s in 0.25 s and down again (the turning keeper), exact joints
// and gyro at 200 Hz, continuous encoders. The wheel increments give the mean yaw rate over each interval,
// which is the rate at its middle: fused at the interval's end it lags the gyro by 2.5 ms, and the heading
// ended 2.7 mrad behind the truth (turning_keeper). THEN the heading follows the truth within 0.1 mrad
// through the spin and after it.
TEST(NavFuserTiming, WheelRatesFusedAtTheirIntervalMiddle) {
  NavFuserParams params;
  params.wheels.encoder_ticks_per_rev = 0;
  params.wheels.angle_noise_rad = 1e-6;
  const double peak = 1.2, ramp_s = 0.25, hold_s = 0.5;
  const auto omega = [&](double t) {
    if (t < 0.2) return 0.0;
    t -= 0.2;
    if (t < ramp_s) return peak * t / ramp_s;
    if (t < ramp_s + hold_s) return peak;
    if (t < 2 * ramp_s + hold_s) return peak * (2 * ramp_s + hold_s - t) / ramp_s;
    return 0.0;
  };
  // Heading: the integral of the piecewise-linear rate, exact by the trapezoid rule on a 0.1 ms grid.
  const auto heading = [&](double t) {
    double th = 0.0;
    const double h = 1e-4;
    for (double s = 0.0; s + h <= t + 1e-12; s += h) th += 0.5 * h * (omega(s) + omega(s + h));
    return th;
  };
  NavFuser fuser(params);
  const double half_track = params.wheels.separation_m / (2.0 * params.wheels.radius_m);
  double max_error = 0.0, th = 0.0;
  std::vector<NavOutput> out;
  for (int k = 0; k <= 300; ++k) {  // 1.5 s at 200 Hz
    const double t = k * 0.005;
    if (k > 0) th += heading(t) - heading(t - 0.005);
    const TimeNs stamp = from_seconds(t);
    fuser.add_joints({stamp, -th * half_track, th * half_track, 0.0});
    fuser.add_imu({stamp, Eigen::Vector3d(0, 0, omega(t)), Eigen::Vector3d(0, 0, 9.81)});
    out.clear();
    fuser.process(&out);
    for (const NavOutput& o : out) {
      const double truth = heading(to_seconds(o.stamp));
      max_error = std::max(max_error, std::abs(wrap_angle(o.state(kTheta) - truth)));
    }
  }
  std::printf("spin to %.1f rad/s: max heading error %.4f mrad\n", peak, max_error * 1e3);
  EXPECT_GT(heading(1.5), 0.8);
  EXPECT_LT(max_error, 1e-4);
}

TEST(NavFuserCamera, CameraPoseAtImageStamps) {
  const robot_sim::DriveProfile profile = robot_sim::example_drive_profile();
  const robot_sim::SensorParams sensors = noisy_sensors(8);
  const NavFuserParams params = params_for(profile, sensors);
  NavFuser fuser;
  run_drive(profile, sensors, params, 30.0, {}, &fuser);
  robot_sim::DriveSimulator truth(profile);
  const geometry::Pose3 mount = pose_from_row_major(params.camera.T_kicker_camera);
  const TimeNs newest = *fuser.camera_history().newest_stamp();
  int checked = 0;
  double max_pos = 0.0, max_ang = 0.0;
  for (TimeNs t = 28'000'000'000LL + 16'666'667; t < newest; t += 33'333'333) {
    const auto pose = fuser.camera_history().lookup(t);
    ASSERT_TRUE(pose.has_value()) << t;
    const robot_sim::RobotTruth tr = truth.at(t);
    const geometry::Pose3 expected = geometry::camera_pose_in_world(tr.pose, tr.kicker_rad, mount);
    max_pos = std::max(max_pos, (pose->translation - expected.translation).norm());
    max_ang = std::max(max_ang, pose->rotation.angularDistance(expected.rotation) * 180 / M_PI);
    ++checked;
  }
  std::printf("camera pose at %d image stamps: max position error %.3f m, max rotation error %.3f deg\n",
              checked, max_pos, max_ang);
  EXPECT_GE(checked, 55);
  EXPECT_LT(max_pos, 0.3);
  EXPECT_LT(max_ang, 1.0);
  EXPECT_GE(to_seconds(newest - *fuser.camera_history().oldest_stamp()), 2.5);
}

// Found by fuzz_nav_fuser: stamps no ROS 2 Time can carry overflowed stamp differences downstream.
TEST(NavFuserInput, StampsOutsideAnyRosTimeAreRejectedAsNonFinite) {
  NavFuser fuser;
  ImuSample imu;
  imu.stamp = std::numeric_limits<TimeNs>::min();
  EXPECT_EQ(fuser.add_imu(imu), InputStatus::kNonFinite);
  JointSample joints;
  joints.stamp = kMaxStampNs + 1;
  EXPECT_EQ(fuser.add_joints(joints), InputStatus::kNonFinite);
  imu.stamp = joints.stamp = 1'700'000'000'000'000'000;
  EXPECT_EQ(fuser.add_joints(joints), InputStatus::kAccepted);
  EXPECT_EQ(fuser.add_imu(imu), InputStatus::kAccepted);
  EXPECT_EQ(fuser.diagnostics().rejected_non_finite, 2u);
}

// Found by the bad_messages sweep: an IMU sample with an infinite accelerometer was fused (only gyro z was
// checked, though the accelerometer was documented as checked).
TEST(NavFuserInput, ANonFiniteValueAnywhereInAnImuSampleRejectsIt) {
  NavFuser fuser;
  ImuSample imu;
  imu.stamp = 1'000'000'000;
  imu.accel_mps2.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(fuser.add_imu(imu), InputStatus::kNonFinite);
  imu.accel_mps2.z() = 9.81;
  imu.gyro_radps.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(fuser.add_imu(imu), InputStatus::kNonFinite);
  imu.gyro_radps.x() = 0.0;
  EXPECT_EQ(fuser.add_imu(imu), InputStatus::kAccepted);
  EXPECT_EQ(fuser.diagnostics().rejected_non_finite, 2u);
}

}  // namespace
}  // namespace msl::nav_fuser
