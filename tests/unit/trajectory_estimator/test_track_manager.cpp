// TrackManager: two real balls among distractors (3 static in the world, 1 moving with the robot) seen by a
// robot driving 1 m/s with the upper body turning 0.5 rad/s, camera poses from a PoseHistory (200 Hz, noisy);
// and bad input. Seeds 100..119 (20 scenes).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include "msl/trajectory_estimator/track_manager.hpp"
#include "scene_sim.hpp"

namespace msl::trajectory_estimator {
namespace {

struct SceneOutcome {
  std::map<std::uint32_t, std::set<int>> labels;  // track id -> balls it was matched to
  std::map<int, int> outputs_per_ball;
  int unmatched_outputs = 0;
  int swaps = 0;
  double max_error_m = 0.0;
  ManagerCounters counters;
};

SceneOutcome run_scene(unsigned seed) {
  std::mt19937 rng(seed);
  const auto camera = sim::default_camera();
  const sim::RobotMotion robot = sim::moving_robot();
  sim::Kick balls[2] = {sim::make_lob(9.2, 42.0, Eigen::Vector2d(-7.0, 0.3), 0.05),
                        sim::make_lob(9.0, 32.0, Eigen::Vector2d(-6.3, -1.4), 0.25)};
  for (sim::Kick& b : balls) {  // real balls: drag (the estimator's default model, Cd unknown to it)
    b.model = MotionModelType::kDrag;
    b.physics.drag_coefficient = 0.28;
  }
  const std::vector<Eigen::Vector3d> static_distractors = {
      {-6.0, 1.5, 0.11}, {-5.0, -2.2, 0.9}, {5.0, -9.5, 2.0}};  // floor, air, audience (outside the field)
  const Eigen::Vector3d with_robot_in_camera(0.4, 0.2, 3.0);    // fixed in the camera optical frame
  EstimatorParams params;
  params.measurement.pose_position_sigma_m = 0.0035;
  params.measurement.pose_heading_sigma_rad = 0.0007;
  TrackManager manager(params);
  geometry::PoseHistory history;
  std::normal_distribution<double> n01(0.0, 1.0);
  for (double t = -0.2; t < 1.3; t += 0.005) {
    geometry::Pose3 p = robot.camera_pose(t);
    p.translation += 0.005 * Eigen::Vector3d(n01(rng), n01(rng), 0.0);
    p.rotation = (geometry::yaw_rotation(0.001 * n01(rng)) * p.rotation).normalized();
    history.insert(sim::stamp_of(t), p);
  }
  SceneOutcome out;
  for (int k = 0; k < 33; ++k) {  // 1.1 s, before either ball lands
    const double t = k / sim::kFps;
    const TimeNs stamp = sim::stamp_of(t);
    const geometry::Pose3 pose = robot.camera_pose(t);
    std::vector<BallCandidate> cands;
    for (const auto& b : balls) {
      if (t < b.t0_s) continue;
      if (auto c = sim::render(b.at(t).head<3>(), pose, camera, &rng)) cands.push_back(*c);
    }
    for (const auto& d : static_distractors) {
      if (auto c = sim::render(d, pose, camera, &rng)) cands.push_back(*c);
    }
    if (auto c = sim::render(pose.transform(with_robot_in_camera), pose, camera, &rng)) cands.push_back(*c);
    std::shuffle(cands.begin(), cands.end(), rng);
    const FrameOutput f = manager.process_frame(stamp, history, camera, cands);
    for (const TrackOutput& o : f.tracks) {
      if (o.phase != TrackPhase::kMl && o.phase != TrackPhase::kEkf) continue;
      // Matched to a ball: within 1 m, or within its own position ellipsoid at chi-square 3, 99.99 % (about
      // 1300 outputs per run: at 99.9 % one would fall outside by chance).
      int best = -1;
      double best_d = 1e9, best_m2 = 1e9;
      for (int i = 0; i < 2; ++i) {
        if (t < balls[i].t0_s) continue;
        const Eigen::Vector3d e = o.estimate.state.head<3>() - balls[i].at(t).head<3>();
        const double m2 = e.dot(o.estimate.covariance.topLeftCorner<3, 3>().ldlt().solve(e));
        if (m2 < best_m2) {
          best_m2 = m2;
          best_d = e.norm();
          best = i;
        }
      }
      if (best < 0 || (best_d > 1.0 && best_m2 > 21.11)) {
        if (std::getenv("TM_DEBUG"))
          std::printf(
              "unmatched t=%.3f id %u phase %s n %d p %.2f %.2f %.2f v %.2f %.2f %.2f d %.2f cost %.2f\n", t,
              o.id, to_string(o.phase), o.measurements, o.estimate.state[0], o.estimate.state[1],
              o.estimate.state[2], o.estimate.state[3], o.estimate.state[4], o.estimate.state[5], best_d,
              o.ml_normalized_cost);
        ++out.unmatched_outputs;
        continue;
      }
      out.max_error_m = std::max(out.max_error_m, best_d);
      out.labels[o.id].insert(best);
      ++out.outputs_per_ball[best];
    }
  }
  for (const auto& [id, l] : out.labels) out.swaps += l.size() > 1 ? 1 : 0;
  out.counters = manager.counters();
  return out;
}

TEST(TrackManager, ConfirmsBothBallsRejectsDistractorsNoSwaps) {
  int scenes_ok = 0;
  ManagerCounters total;
  double max_err = 0.0;
  for (unsigned seed = 100; seed < 120; ++seed) {
    const SceneOutcome s = run_scene(seed);
    total += s.counters;
    max_err = std::max(max_err, s.max_error_m);
    EXPECT_GE(s.outputs_per_ball.count(0) ? s.outputs_per_ball.at(0) : 0, 10) << "seed " << seed;
    EXPECT_GE(s.outputs_per_ball.count(1) ? s.outputs_per_ball.at(1) : 0, 10) << "seed " << seed;
    EXPECT_EQ(s.unmatched_outputs, 0) << "seed " << seed;
    EXPECT_EQ(s.swaps, 0) << "seed " << seed;
    // Only the two balls were ever confirmed (a ball may be re-confirmed after a re-segmentation, never a
    // distractor: every confirmed id matched a ball).
    EXPECT_EQ(s.counters.tracks_confirmed, s.labels.size()) << "seed " << seed;
    scenes_ok += (s.unmatched_outputs == 0 && s.swaps == 0 && s.labels.size() >= 2) ? 1 : 0;
  }
  std::printf(
      "[manager] %d/20 scenes clean; totals: created %lu confirmed %lu rejected: outside_field %lu static "
      "%lu "
      "moves_with_camera %lu not_ballistic %lu; ml fits %lu (unusable %lu), ekf updates %lu (gated %lu), "
      "segments nis %lu; max ball error %.3f m (early ML fits at 10-12 m range)\n",
      scenes_ok, (unsigned long)total.tracks_created, (unsigned long)total.tracks_confirmed,
      (unsigned long)total.tracks_rejected_outside_field, (unsigned long)total.tracks_rejected_static,
      (unsigned long)total.tracks_rejected_moves_with_camera,
      (unsigned long)total.tracks_rejected_not_ballistic, (unsigned long)total.ml_fits,
      (unsigned long)total.ml_fits_unusable, (unsigned long)total.ekf_updates, (unsigned long)total.ekf_gated,
      (unsigned long)total.segments_from_nis, max_err);
  EXPECT_EQ(scenes_ok, 20);
  EXPECT_GT(total.tracks_rejected_moves_with_camera, 0u);
  EXPECT_GT(total.tracks_rejected_static, 0u);
  // The audience distractor is still: rejected static (its world-point gate holds while the camera turns),
  // not outside_field.
}

TEST(TrackManager, BadInputIsCountedNeverACrash) {
  const auto camera = sim::default_camera();
  EstimatorParams params;
  TrackManager m(params);
  const geometry::Pose3 pose = sim::static_robot().camera_pose(0.0);
  BallCandidate good{320, 240, 6.0, 0.5, 0.5, 1.0};
  std::vector<BallCandidate> bad = {
      {NAN, 240, 6, 0.5, 0.5, 1},   {320, INFINITY, 6, 0.5, 0.5, 1}, {320, 240, NAN, 0.5, 0.5, 1},
      {320, 240, 0.0, 0.5, 0.5, 1}, {320, 240, -3.0, 0.5, 0.5, 1},   {320, 240, 1e6, 0.5, 0.5, 1},
      {-50, 240, 6, 0.5, 0.5, 1},   {320, 900, 6, 0.5, 0.5, 1},      good};
  bad.back().sigma_center_px = NAN;  // accepted with the default sigma
  bad.back().sigma_radius_px = -1.0;
  FrameOutput f = m.process_frame(1'000'000'000, pose, camera, bad);
  EXPECT_TRUE(f.processed);
  EXPECT_EQ(f.counters.candidates_in, 9u);
  EXPECT_EQ(f.counters.candidates_non_finite, 3u);
  EXPECT_EQ(f.counters.candidates_bad_radius, 3u);
  EXPECT_EQ(f.counters.candidates_outside_image, 2u);
  EXPECT_EQ(f.counters.candidates_sigma_defaulted, 1u);
  EXPECT_EQ(f.counters.tracks_created, 1u);
  // Out-of-order and repeated stamps are dropped.
  EXPECT_FALSE(m.process_frame(900'000'000, pose, camera, {good}).processed);
  EXPECT_FALSE(m.process_frame(1'000'000'000, pose, camera, {good}).processed);
  // No pose, or a NaN pose: dropped.
  EXPECT_FALSE(m.process_frame(1'033'000'000, std::nullopt, camera, {good}).processed);
  geometry::Pose3 nan_pose = pose;
  nan_pose.translation.x() = NAN;
  EXPECT_FALSE(m.process_frame(1'034'000'000, nan_pose, camera, {good}).processed);
  geometry::PoseHistory empty;
  EXPECT_FALSE(m.process_frame(1'035'000'000, empty, camera, {good}).processed);
  // 1000 candidates in one frame: bounded to max_candidates_per_frame, tracks bounded to max_tracks.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0, 639), v(0, 479), r(2, 30), sc(-1, 2);
  std::vector<BallCandidate> many;
  for (int i = 0; i < 1000; ++i) many.push_back({u(rng), v(rng), r(rng), 0.5, 0.5, i == 7 ? NAN : sc(rng)});
  f = m.process_frame(1'066'000'000, pose, camera, many);
  EXPECT_TRUE(f.processed);
  EXPECT_EQ(f.counters.candidates_over_limit, 1000u - params.tracker.max_candidates_per_frame);
  EXPECT_LE(m.live_track_count(), params.tracker.max_tracks);
  EXPECT_LE(m.track_count(), params.tracker.max_tracks + params.tracker.max_clutter);
  EXPECT_GT(f.counters.tracks_not_created_limit, 0u);
  for (int k = 0; k < 10; ++k) m.process_frame(1'100'000'000 + k * 33'333'333, pose, camera, many);
  EXPECT_LE(m.live_track_count(), params.tracker.max_tracks);
  EXPECT_LE(m.track_count(), params.tracker.max_tracks + params.tracker.max_clutter);
  const ManagerCounters& c = m.counters();
  EXPECT_EQ(c.frames_dropped_out_of_order, 2u);
  EXPECT_EQ(c.frames_dropped_no_pose, 3u);
  EXPECT_EQ(c.frames_processed, 12u);
  std::printf(
      "[bad input] processed %lu, dropped out-of-order %lu, no pose %lu, candidates over limit %lu, "
      "non-finite %lu, bad radius %lu, outside image %lu, tracks not created (limit) %lu\n",
      (unsigned long)c.frames_processed, (unsigned long)c.frames_dropped_out_of_order,
      (unsigned long)c.frames_dropped_no_pose, (unsigned long)c.candidates_over_limit,
      (unsigned long)c.candidates_non_finite, (unsigned long)c.candidates_bad_radius,
      (unsigned long)c.candidates_outside_image, (unsigned long)c.tracks_not_created_limit);
}

}  // namespace
}  // namespace msl::trajectory_estimator

namespace msl::trajectory_estimator {
namespace {

// A lob that bounces (restitution 0.65, tangential 0.8, as the shipped physics) seen by the static robot,
// seed 31: the track keeps its id through the predicted bounce, starts segment 1, and stays on the ball.
TEST(TrackManager, PredictedBounceStartsANewSegmentOnTheSameTrack) {
  const auto camera = sim::default_camera();
  const sim::RobotMotion robot = sim::static_robot();
  const sim::Kick kick = sim::make_lob(9.2, 42.0, Eigen::Vector2d(-6.0, 0.3));
  const MotionModel model;
  const double t_imp = kick.impact_time();
  const Vector6d bounced = model.bounce(kick.at(t_imp));
  const auto truth = [&](double t) { return t < t_imp ? kick.at(t) : model.propagate(bounced, t - t_imp); };
  TrackManager manager;
  std::mt19937 rng(31);
  std::set<std::uint32_t> ids;
  int post_bounce_outputs = 0;
  double max_post_err = 0.0;
  int max_segment = 0;
  for (int k = 0; k < 60; ++k) {
    const double t = 0.02 + k / sim::kFps;
    std::vector<BallCandidate> c;
    if (auto x = sim::render(truth(t).head<3>(), robot.camera_pose(t), camera, &rng)) c.push_back(*x);
    const FrameOutput f = manager.process_frame(sim::stamp_of(t), robot.camera_pose(t), camera, c);
    for (const auto& o : f.tracks) {
      if (o.phase != TrackPhase::kEkf) continue;
      ids.insert(o.id);
      max_segment = std::max(max_segment, o.segment);
      if (t > t_imp && o.updated) {
        ++post_bounce_outputs;
        max_post_err = std::max(max_post_err, (o.estimate.state.head<3>() - truth(t).head<3>()).norm());
      }
    }
  }
  std::printf(
      "[bounce] ids %zu, max segment %d, post-bounce updated outputs %d, max error %.3f m, bounces %lu\n",
      ids.size(), max_segment, post_bounce_outputs, max_post_err,
      (unsigned long)manager.counters().segments_from_bounce);
  EXPECT_EQ(ids.size(), 1u);
  EXPECT_EQ(manager.counters().segments_from_bounce, 1u);
  EXPECT_GE(max_segment, 1);
  EXPECT_GE(post_bounce_outputs, 3);
  EXPECT_LT(max_post_err, 0.3);
}

}  // namespace
}  // namespace msl::trajectory_estimator
