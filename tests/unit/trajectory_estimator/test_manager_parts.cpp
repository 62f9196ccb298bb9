// The multi-target manager's parts, one failure class each: the innovation shared by the association gate and
// the EKF, the gated assignment, the rejection tests with their values, and the lifecycle (clutter recognised
// once, the budget never keeping a kicked ball out, two balls in flight, a ball hidden mid-flight keeping its
// id, a failed refit handing off to the EKF). Static robot near our goal, default camera, 0.1 px candidates,
// seeds stated per test.
#include <cstdio>
#include <cstdlib>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include "msl/trajectory_estimator/association.hpp"
#include "msl/trajectory_estimator/chi_square.hpp"
#include "msl/trajectory_estimator/ekf.hpp"
#include "msl/trajectory_estimator/ml_estimator.hpp"
#include "msl/trajectory_estimator/rejection.hpp"
#include "msl/trajectory_estimator/track_manager.hpp"
#include "scene_sim.hpp"

namespace msl::trajectory_estimator {
namespace {

constexpr double kSigma = 0.1;

// Audience points beyond our goal line and the side lines, seen by the static robot.
std::vector<Eigen::Vector3d> audience(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> y(-6.0, 6.0), z(0.8, 3.0);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double zi = z(rng), yi = y(rng);  // gcc's order of the arguments, the same under every compiler
    out.emplace_back(14.0, yi, zi);
  }
  return out;
}

Measurement measure(const Eigen::Vector3d& p, double t, const sim::RobotMotion& robot, std::mt19937* rng) {
  const auto c = sim::render(p, robot.camera_pose(t), sim::default_camera(), rng, kSigma);
  EXPECT_TRUE(c.has_value());
  return *make_measurement(*c, sim::stamp_of(t), sim::default_camera(), robot.camera_pose(t),
                           MeasurementParams{}, sim::kBallRadius)
              .measurement;
}

TEST(Association, InnovationIsTheEkfsAndTheGateAssignsTheNearest) {
  // GIVEN an EKF seeded from an ML fit of a lob, and its predicted measurement at the next frame
  std::mt19937 rng(9101);
  const sim::Kick kick = sim::make_lob(9.2, 42.0, Eigen::Vector2d(-7.0, 0.3));
  sim::ObserveOptions opt;
  opt.max_measurements = 12;
  opt.pixel_sigma_px = kSigma;
  const sim::Observation obs =
      sim::observe(kick, sim::static_robot(), sim::default_camera(), MeasurementParams{}, opt, &rng);
  const std::vector<Measurement> head(obs.measurements.begin(), obs.measurements.begin() + 10);
  const MotionModel model;
  const MlResult fit = MlEstimator(MlParams{}, model).fit(head, head.front().stamp);
  ASSERT_TRUE(fit.verdict.usable());
  EkfParams ep;
  ep.gate_probability = 0.999999;
  TrajectoryEkf ekf(ep, model);
  ekf.initialize(fit.flight, head.back().stamp);
  const Measurement& next = obs.measurements[10];
  TrajectoryEkf predicted = ekf;
  predicted.predict(next.stamp);  // P += Q dt, as the update does first
  const StateEstimate e = predicted.estimate_at(next.stamp);
  const Eigen::Matrix3d h = measurement_jacobian(e.state.head<3>(), next.camera_position);
  const Eigen::Matrix3d hph = h * e.covariance.topLeftCorner<3, 3>() * h.transpose();
  const Eigen::Vector3d hz = measurement_function(e.state.head<3>(), next.camera_position);
  const Eigen::Matrix3d r = next.covariance + stamp_covariance(e.state.head<3>(), e.state.tail<3>(),
                                                               next.camera_position, next.stamp_sigma_s);
  // WHEN the association's innovation and the EKF's update look at the same measurement
  const Innovation in = innovation(next.z, r, hz, hph);
  TrajectoryEkf copy = ekf;
  const EkfUpdateResult u = copy.update(next);
  // THEN they agree (one definition), and the assignment takes the ball, not a point 1 m beside it
  EXPECT_NEAR(in.nis, u.nis, 1e-6 * std::max(1.0, u.nis));
  EXPECT_LT((in.y - u.innovation).norm(), 1e-9);
  Measurement beside = measure(kick.at(to_seconds(next.stamp) - 1.0).head<3>() + Eigen::Vector3d(0, 1.0, 0),
                               to_seconds(next.stamp) - 1.0, sim::static_robot(), &rng);
  const std::vector<int> a =
      associate_predicted({{0, hz,
                            hph + stamp_covariance(e.state.head<3>(), e.state.tail<3>(), next.camera_position,
                                                   next.stamp_sigma_s)}},
                          {beside, next}, chi_square_quantile(0.999, 3.0));
  EXPECT_EQ(a[0], -1);
  EXPECT_EQ(a[1], 0);
}

TEST(Rejection, EachTestSaysWhichAndByHowMuch) {
  std::mt19937 rng(9201);
  const sim::RobotMotion still = sim::static_robot();
  const TrackerParams tp;
  const auto series = [&](const std::function<Eigen::Vector3d(double)>& p, const sim::RobotMotion& robot) {
    std::vector<Measurement> ms;
    for (int k = 0; k < 4; ++k) ms.push_back(measure(p(k / 30.0), k / 30.0, robot, &rng));
    return ms;
  };
  // A still object on the field, still camera: static, with the chi-square value under its limit.
  const auto st = series([](double) { return Eigen::Vector3d(-6.0, 1.0, 0.11); }, still);
  const Rejection rs = reject_unfitted(st, still.camera_pose(0.1), still.camera_pose(0.0), tp);
  EXPECT_EQ(rs.reason, RejectReason::kStatic);
  EXPECT_LE(rs.value, rs.limit);
  // Something moving beyond the field (a flag waved in the audience, 6 m/s): outside_field by the distance
  // beyond field + margin.
  const auto au = series([](double t) { return Eigen::Vector3d(14.0, 2.0 + 6.0 * t, 2.0); }, still);
  const Rejection ra = reject_unfitted(au, still.camera_pose(0.1), still.camera_pose(0.0), tp);
  EXPECT_EQ(ra.reason, RejectReason::kOutsideField);
  EXPECT_GT(ra.value, 0.0);  // metres beyond (range from a 2 px radius at 25 m: roughly)
  EXPECT_EQ(ra.limit, 0.0);
  // A point fixed in the camera frame while the robot turns 0.5 rad/s: locked to the camera, but the camera
  // has not yet turned 0.1 rad after 3 frames: wait; after 8 frames: moves_with_camera.
  sim::RobotMotion turning = still;
  turning.kicker_rate_radps = 0.5;
  const Eigen::Vector3d in_camera(0.3, 0.1, 3.0);
  std::vector<Measurement> locked;
  for (int k = 0; k < 8; ++k)
    locked.push_back(measure(turning.camera_pose(k / 30.0).transform(in_camera), k / 30.0, turning, &rng));
  const std::vector<Measurement> first4(locked.begin(), locked.begin() + 4);
  const Rejection early = reject_unfitted(first4, turning.camera_pose(0.1), turning.camera_pose(0.0), tp);
  EXPECT_EQ(early.reason, RejectReason::kNone);
  EXPECT_TRUE(early.wait);
  const Rejection late = reject_unfitted(locked, turning.camera_pose(7 / 30.0), turning.camera_pose(0.0), tp);
  EXPECT_EQ(late.reason, RejectReason::kMovesWithCamera);
  EXPECT_LT(late.value, late.limit);
  // A ball in flight passes every test.
  const sim::Kick kick = sim::make_lob(9.2, 42.0, Eigen::Vector2d(-7.0, 0.3));
  const auto fl = series([&](double t) { return Eigen::Vector3d(kick.at(t + 0.02).head<3>()); }, still);
  const Rejection rf = reject_unfitted(fl, still.camera_pose(0.1), still.camera_pose(0.0), tp);
  EXPECT_EQ(rf.reason, RejectReason::kNone);
  EXPECT_FALSE(rf.wait);
}

// A scene of balls among audience clutter, frame by frame; per ball the ids of confirmed tracks near it.
struct Scene {
  std::vector<sim::Kick> balls;
  std::vector<Eigen::Vector3d> clutter;
  std::vector<std::pair<double, double>> hidden;  // (from, to) scene times a ball is hidden
  double duration_s = 1.2;
};

struct SceneRun {
  std::vector<std::set<std::uint32_t>> ids;  // per ball
  std::vector<int> updated;                  // per ball: confirmed, updated outputs on it
  ManagerCounters counters;
  int false_outputs = 0;
};

SceneRun run_scene(const Scene& s, const EstimatorParams& params, unsigned seed) {
  std::mt19937 rng(seed);
  const sim::RobotMotion robot = sim::static_robot();
  const auto camera = sim::default_camera();
  TrackManager m(params);
  SceneRun out;
  out.ids.resize(s.balls.size());
  out.updated.assign(s.balls.size(), 0);
  for (int k = 0; k / sim::kFps < s.duration_s; ++k) {
    const double t = k / sim::kFps;
    std::vector<BallCandidate> c;
    for (std::size_t b = 0; b < s.balls.size(); ++b) {
      const sim::Kick& kick = s.balls[b];
      bool hide = false;
      for (const auto& [from, to] : s.hidden) hide = hide || (t >= from && t < to);
      const Vector6d x = t <= kick.t0_s ? kick.x0 : kick.at(t);
      if (t > kick.t0_s && (hide || t > kick.impact_time())) continue;
      if (auto r = sim::render(x.head<3>(), robot.camera_pose(t), camera, &rng, kSigma)) c.push_back(*r);
    }
    for (const auto& p : s.clutter)
      if (auto r = sim::render(p, robot.camera_pose(t), camera, &rng, kSigma)) c.push_back(*r);
    std::shuffle(c.begin(), c.end(), rng);
    const FrameOutput f = m.process_frame(sim::stamp_of(t), robot.camera_pose(t), camera, c);
    for (const TrackOutput& o : f.tracks) {
      if (o.phase != TrackPhase::kMl && o.phase != TrackPhase::kEkf) continue;
      bool matched = false;
      for (std::size_t b = 0; b < s.balls.size(); ++b) {
        if (t <= s.balls[b].t0_s || t > s.balls[b].impact_time()) continue;
        const Eigen::Vector3d e = o.estimate.state.head<3>() - s.balls[b].at(t).head<3>();
        // Within 1 m, or within its own 3-sigma position ellipsoid (early fits of a far ball).
        if (e.norm() < 1.0 || e.dot(o.estimate.covariance.topLeftCorner<3, 3>().ldlt().solve(e)) < 16.27) {
          out.ids[b].insert(o.id);
          out.updated[b] += o.updated ? 1 : 0;
          matched = true;
        }
      }
      // A coasting output (a bounce predicted after this test stops drawing the ball) claims nothing new.
      out.false_outputs += matched || !o.updated ? 0 : 1;
      if (!matched && std::getenv("TM_DEBUG"))
        std::printf("false output t=%.3f id %u %s n %d p %.2f %.2f %.2f\n", t, o.id, to_string(o.phase),
                    o.measurements, o.estimate.state[0], o.estimate.state[1], o.estimate.state[2]);
    }
  }
  out.counters = m.counters();
  return out;
}

sim::Kick lob_from(double t0, const Eigen::Vector2d& landing, double speed = 9.2, double elevation = 40.0) {
  return sim::make_lob(speed, elevation, landing, t0);
}

TEST(Lifecycle, ClutterIsRecognisedOnceAndTheBudgetNeverKeepsAKickedBallOut) {
  // GIVEN 20 audience points visible for 1.2 s, a budget of 6 live tracks, and a lob kicked at 0.6 s
  std::mt19937 rng(9301);
  Scene s;
  s.clutter = audience(20, rng);
  s.balls = {lob_from(0.6, Eigen::Vector2d(-7.0, 0.3))};
  s.duration_s = 1.3;
  EstimatorParams params;
  params.tracker.max_tracks = 6;
  const SceneRun r = run_scene(s, params, 9302);
  std::printf(
      "[clutter] created %lu for 20 clutter points + 1 ball, rejected outside_field %lu static %lu, "
      "evicted %lu, not created %lu; ball ids %zu, updated outputs %d\n",
      (unsigned long)r.counters.tracks_created, (unsigned long)r.counters.tracks_rejected_outside_field,
      (unsigned long)r.counters.tracks_rejected_static, (unsigned long)r.counters.tracks_evicted_budget,
      (unsigned long)r.counters.tracks_not_created_limit, r.ids[0].size(), r.updated[0]);
  // THEN each clutter point costs about one track for the whole run (not one per frame) ...
  EXPECT_LE(r.counters.tracks_created, 20u + 10u);
  // ... and the ball is tracked under one id, with no false output.
  EXPECT_EQ(r.ids[0].size(), 1u);
  EXPECT_GE(r.updated[0], 10);
  EXPECT_EQ(r.false_outputs, 0);
}

TEST(Lifecycle, TwoBallsInFlightBothGetTracks) {
  // GIVEN two lobs kicked 0.3 s apart among 10 audience points
  std::mt19937 rng(9401);
  Scene s;
  s.clutter = audience(10, rng);
  s.balls = {lob_from(0.1, Eigen::Vector2d(-7.0, 0.3)),
             lob_from(0.4, Eigen::Vector2d(-6.5, -1.5), 9.0, 33.0)};
  s.duration_s = 1.4;
  const SceneRun r = run_scene(s, EstimatorParams{}, 9402);
  std::printf("[two balls] ball 1: ids %zu updated %d; ball 2: ids %zu updated %d; false outputs %d\n",
              r.ids[0].size(), r.updated[0], r.ids[1].size(), r.updated[1], r.false_outputs);
  // THEN both are tracked, each under one id, and nothing else is confirmed.
  EXPECT_EQ(r.ids[0].size(), 1u);
  EXPECT_EQ(r.ids[1].size(), 1u);
  EXPECT_GE(r.updated[0], 10);
  EXPECT_GE(r.updated[1], 10);
  EXPECT_EQ(r.false_outputs, 0);
}

TEST(Lifecycle, ABallHiddenForEightFramesKeepsItsTrackId) {
  // GIVEN a lob hidden for 8 frames, once early (the track has only its ML fit) and once late (EKF running)
  for (const double hide_from : {0.2, 0.55}) {
    Scene s;
    s.balls = {lob_from(0.0, Eigen::Vector2d(-7.0, 0.3))};
    s.hidden = {{hide_from, hide_from + 8.0 / sim::kFps}};
    const SceneRun r = run_scene(s, EstimatorParams{}, 9501);
    std::printf("[hidden from %.2f s] ids %zu, updated outputs %d, lost %lu\n", hide_from, r.ids[0].size(),
                r.updated[0], (unsigned long)r.counters.tracks_lost);
    // THEN the track coasts through the gap and takes the ball back under the same id.
    EXPECT_EQ(r.ids[0].size(), 1u) << "hidden from " << hide_from;
    EXPECT_GE(r.updated[0], 12) << "hidden from " << hide_from;
    EXPECT_EQ(r.false_outputs, 0);
  }
}

TEST(Lifecycle, AFailedRefitHandsOffToTheEkfInsteadOfStalling) {
  // GIVEN a lob in ML phase whose 8th candidate is 1.2 px off (a blob merged with a shirt), and an
  // association gate wide enough (chi-square 1 - 1e-7) to take it: a refit with it is inconsistent
  const double off = 1.2;
  std::mt19937 rng(9601);
  const sim::RobotMotion robot = sim::static_robot();
  const auto camera = sim::default_camera();
  const sim::Kick kick = lob_from(0.0, Eigen::Vector2d(-7.0, 0.3));
  EstimatorParams params;
  params.tracker.association_gate_probability = 1.0 - 1e-7;
  TrackManager m(params);
  std::set<TrackPhase> phases;
  for (int k = 1; k < 25; ++k) {
    const double t = k / sim::kFps;
    auto c = sim::render(kick.at(t).head<3>(), robot.camera_pose(t), camera, &rng, kSigma);
    ASSERT_TRUE(c.has_value());
    if (k == 8) c->v_px += off;
    for (const TrackOutput& o : m.process_frame(sim::stamp_of(t), robot.camera_pose(t), camera, {*c}).tracks)
      phases.insert(o.phase);
  }
  const ManagerCounters& n = m.counters();
  std::printf(
      "[hand-off] ml fits %lu (unusable: cost %lu, sigma %lu), ekf from the last usable fit %lu, ekf "
      "updates %lu (gated %lu), tracks %lu\n",
      (unsigned long)n.ml_fits, (unsigned long)n.ml_unusable_cost, (unsigned long)n.ml_unusable_covariance,
      (unsigned long)n.ekf_from_last_fit, (unsigned long)n.ekf_updates, (unsigned long)n.ekf_gated,
      (unsigned long)n.tracks_created);
  // THEN a failed refit hands the track to the EKF from its last usable fit (counted), under one track.
  EXPECT_GE(n.ml_unusable_cost, 1u);
  EXPECT_GE(n.ekf_from_last_fit, 1u);
  EXPECT_TRUE(phases.count(TrackPhase::kEkf));
  EXPECT_EQ(n.tracks_created, 1u);
}

TEST(Output, InitialStateIsTheFitsAtItsReferenceTimeAndTheApexOnlyAhead) {
  // GIVEN a lob tracked to its landing by the default manager (drag model, EKF on the initial state)
  std::mt19937 rng(9701);
  const sim::RobotMotion robot = sim::static_robot();
  const auto camera = sim::default_camera();
  const sim::Kick kick = lob_from(0.0, Eigen::Vector2d(-7.0, 0.3));
  const EstimatorParams params;
  const MotionModel model(params.motion_model, params.physics);
  TrackManager m(params);
  std::optional<TimeNs> reference;
  int ekf_outputs = 0, rising = 0, falling = 0;
  double worst_m = 0.0;
  for (int k = 1; k / sim::kFps < kick.impact_time(); ++k) {
    const double t = k / sim::kFps;
    auto c = sim::render(kick.at(t).head<3>(), robot.camera_pose(t), camera, &rng, kSigma);
    if (!c) continue;
    for (const TrackOutput& o :
         m.process_frame(sim::stamp_of(t), robot.camera_pose(t), camera, {*c}).tracks) {
      if (o.phase != TrackPhase::kEkf) continue;
      ++ekf_outputs;
      // THEN the published initial state is the filter's state at its reference time (paper 3.5): a time
      // before this frame that stays while the EKF runs, from which the model gives this frame's estimate
      EXPECT_LT(o.initial.stamp, o.estimate.stamp);
      if (!reference) reference = o.initial.stamp;
      EXPECT_EQ(o.initial.stamp, *reference);
      Vector7d x;
      x << o.initial.state, o.drag_coefficient;
      const Vector6d now = model.propagate_flight(x, to_seconds(o.estimate.stamp - o.initial.stamp), nullptr);
      worst_m = std::max(worst_m, (now.head<3>() - o.estimate.state.head<3>()).norm());
      // ... and an apex only while the ball still rises.
      const bool ahead = o.estimate.state[5] > 0.0;
      EXPECT_EQ(o.apex.has_value(), ahead) << "vz " << o.estimate.state[5];
      (ahead ? rising : falling)++;
    }
  }
  std::printf(
      "[output] %d ekf outputs (%d rising, %d falling), reference %.3f s, initial state -> estimate "
      "within %.2g m\n",
      ekf_outputs, rising, falling, reference ? to_seconds(*reference) : -1.0, worst_m);
  EXPECT_GE(ekf_outputs, 10);
  EXPECT_GT(rising, 0);
  EXPECT_GT(falling, 0);
  EXPECT_LT(worst_m, 1e-6);
}

}  // namespace
}  // namespace msl::trajectory_estimator
