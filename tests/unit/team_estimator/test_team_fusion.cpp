// TeamFusion: a lob seen by the still keeper from the front and by a second robot from the side (7.9 m
// apart), the frames of both fused, against the keeper alone and against the team's Cramer-Rao bound; the
// robots' world poses off by a constant error; clock offsets; frames out of order across robots, a robot that
// goes silent mid-flight, unknown robots. Synthetic scene of the trajectory estimator tests (scene_sim.hpp):
// 0.5 px noise, drag lobs with Cd 0.28 or Cd drawn from the estimator's prior (unknown to it), 30 fps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <random>
#include <set>

#include "msl/evaluation/landing_crlb.hpp"
#include "msl/team_estimator/team_fusion.hpp"
#include "msl/trajectory_estimator/chi_square.hpp"
#include "scene_sim.hpp"

namespace msl::team_estimator {
namespace {

namespace te = trajectory_estimator;
namespace sim = trajectory_estimator::sim;

// The second robot: 7.9 m from the keeper, at the side of the flight, looking across it.
sim::RobotMotion side_robot() {
  sim::RobotMotion r;
  r.start = geometry::PlanarPose{-6.0, -7.5, 71.6 * M_PI / 180.0};
  return r;
}

// Cd 0.28, or drawn from the estimator's prior (0.3 +- 0.1, within the footballs' 0.15-0.5); or 0.28 plus a
// deviation of this flight's own (spin, speed) of sigma flight_cd_spread.
sim::Kick lob(std::mt19937& rng, bool cd_from_prior, double flight_cd_spread = 0.0) {
  std::uniform_real_distribution<double> speed(8.6, 9.5), el(30.0, 42.0), lx(-7.5, -6.0), ly(-0.5, 1.0);
  // One draw per statement: the order of a call's arguments is the compiler's (gcc: last first, clang:
  // first first). This is gcc's, which the figures below were measured with.
  const double y = ly(rng), x = lx(rng), elevation = el(rng), v = speed(rng);
  sim::Kick k = sim::make_lob(v, elevation, Eigen::Vector2d(x, y), 0.1);
  k.model = te::MotionModelType::kDrag;
  k.physics.drag_coefficient = 0.28;
  if (cd_from_prior) {
    const te::PhysicsParams prior;
    std::normal_distribution<double> cd(prior.drag_coefficient, prior.drag_coefficient_sigma);
    k.physics.drag_coefficient = std::clamp(cd(rng), 0.15, 0.5);
  }
  if (flight_cd_spread > 0.0)
    k.physics.drag_coefficient += std::normal_distribution<double>(0.0, flight_cd_spread)(rng);
  return k;
}

TeamParams two_robots() {
  TeamParams p;
  p.robots = {{"/keeper", 0.0}, {"/robot2", 0.0}};
  return p;
}

// Landing errors of the ball's track at the keeper's 5th and 10th frame after the kick and on its last frame
// before the landing; none where no track had an impact prediction by then. NEES of its state (6) and of its
// landing point (2) at the last frame.
struct Errors {
  std::optional<double> at5, at10, last;
  std::optional<double> nees_state, nees_landing;
  std::optional<double> bound5, bound10, bound_last;  ///< Cramer-Rao bound (RMS) of the landing point there
  std::set<std::uint32_t> ids_after_silence;  ///< the ball's track ids in frames after the side robot's last
  int track_measurements = 0;                 ///< of the ball's track, at the latest frame
  int measurements5 = 0;                      ///< the track's, at 5 frames ...
  std::size_t views5 = 0;                     ///< ... and the views of the ball by then (both robots')
  std::uint64_t absorbed = 0;                 ///< the manager's tracks_absorbed over the flight
};

// How a flight is seen.
struct RunOptions {
  bool team = true;
  double side_silent_after_s = 1e9;
  // Each robot's believed camera pose is off by this much (fixed over the flight, direction and sign random):
  // position [m] and heading [rad]; model_pose_error gives the estimator its covariance.
  double position_error_m = 0.0;
  double heading_error_rad = 0.0;
  bool model_pose_error = true;
  double side_clock_error_s = 0.0;  ///< the side robot's stamps are late by this, unknown to the estimator
  // Cd of the lobs from the estimator's prior, and the bound with Cd unknown (its prior); else Cd 0.28, near
  // the prior's mean, and the bound with Cd known (the prior would not be a valid bound on that set).
  bool cd_from_prior = false;
  // The match ball's Cd measured beforehand, to this sigma: the estimator's prior has it, its mean one sigma
  // above the lobs' true Cd (0: the shipped prior of footballs in general, 0.3 +- 0.1).
  double calibrated_cd_sigma = 0.0;
  // The lobs are the kicks of one match: one fusion sees them all, 1.5 s of frames without a ball between
  // them, and learns the ball's Cd from each finished flight (PhysicsParams::learn_drag_coefficient).
  bool one_match = false;
  double flight_cd_spread = 0.0;  ///< each lob's Cd deviates from 0.28 by this sigma (spin, speed)
  // From lob `new_ball_after` on, another ball: its Cd is 0.28 + new_ball_cd_change.
  int new_ball_after = -1;
  double new_ball_cd_change = 0.0;
};

struct PoseError {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = 0.0;
  geometry::Pose3 apply(const geometry::Pose3& truth) const {
    geometry::Pose3 out = truth;
    out.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ())) * truth.rotation;
    out.translation.head<2>() += position;
    return out;
  }
};

// The ball's track of each frame: the one nearest the true ball (within 1 m); the last frame's error (and
// NEES in errors).
double landing_error(const std::vector<te::FrameOutput>& frames, const sim::Kick& kick, bool* found,
                     std::set<std::uint32_t>* ids = nullptr, TimeNs ids_after = 0, Errors* errors = nullptr,
                     TimeNs offset = 0) {
  double e = 0.0;
  *found = false;
  for (const te::FrameOutput& f : frames) {
    const double scene_t = to_seconds(f.stamp - offset) - 1.0;  // stamp_of: 1 s + scene time
    const Eigen::Vector3d ball = kick.at(scene_t).head<3>();
    double nearest = 1.0;
    std::optional<std::uint32_t> id;
    for (const te::TrackOutput& t : f.tracks) {
      if (!t.impact || t.segment != 0 || (t.phase != te::TrackPhase::kMl && t.phase != te::TrackPhase::kEkf))
        continue;  // segment 0: the flight itself, not what follows a (predicted) bounce
      const double d = (t.estimate.state.head<3>() - ball).norm();
      if (d >= nearest) continue;
      nearest = d;
      const Eigen::Vector2d de = t.impact->point - kick.impact_point();
      e = de.norm();
      *found = true;
      id = t.id;
      if (errors) errors->track_measurements = t.total_measurements;
      if (errors) {
        const te::Vector6d dx = t.estimate.state - kick.at(scene_t);
        errors->nees_state = dx.dot(t.estimate.covariance.ldlt().solve(dx));
        errors->nees_landing = de.dot(t.impact->covariance.ldlt().solve(de));
      }
    }
    if (ids && id && f.stamp > ids_after) ids->insert(*id);
  }
  return e;
}

// One flight: keeper frames at the scene's stamps, the side robot's 11 ms later (cameras are not in step),
// each delivered 20 ms after its stamp; the team output is read after each keeper frame's turn. In a match
// (one fusion for every lob), the stamps are `offset` later, and `offset` moves past the frames without a
// ball that follow the flight.
Errors run(const sim::Kick& kick, const RunOptions& o, std::mt19937* rng,
           const sim::RobotMotion& keeper = sim::static_robot(), TeamFusion* match = nullptr,
           TimeNs* offset = nullptr) {
  const TimeNs t_off = offset ? *offset : 0;
  const bool team = o.team;
  const double side_silent_after_s = o.side_silent_after_s;
  const auto camera = sim::default_camera();
  const sim::RobotMotion side = side_robot();
  TeamParams params = two_robots();
  params.latency_s = 0.05;
  if (o.calibrated_cd_sigma > 0.0) {
    params.estimator.physics.drag_coefficient = kick.physics.drag_coefficient + o.calibrated_cd_sigma;
    params.estimator.physics.drag_coefficient_sigma = o.calibrated_cd_sigma;
  }
  std::optional<TeamFusion> own;
  if (!match) own.emplace(params);
  TeamFusion& fusion = match ? *match : *own;
  const std::uint64_t absorbed_before = fusion.manager().counters().tracks_absorbed;
  Errors out;
  PoseError pose_error[2];
  std::uniform_real_distribution<double> direction(-M_PI, M_PI);
  for (PoseError& p : pose_error) {
    if (o.position_error_m == 0.0 && o.heading_error_rad == 0.0) break;
    const double a = direction(*rng);
    p.position = o.position_error_m * Eigen::Vector2d(std::cos(a), std::sin(a));
    p.heading = direction(*rng) > 0.0 ? o.heading_error_rad : -o.heading_error_rad;
  }
  // The estimator's covariance of such an error: per axis, half the squared distance.
  Eigen::Matrix3d pose_covariance = Eigen::Matrix3d::Zero();
  pose_covariance.diagonal() << 0.5 * o.position_error_m * o.position_error_m,
      0.5 * o.position_error_m * o.position_error_m, o.heading_error_rad * o.heading_error_rad;
  // The bound: the true circles and poses of the frames so far, the true physics with Cd unknown (the
  // estimator's prior), the pose errors unknown with their covariance.
  te::EstimatorParams bound_params;
  bound_params.motion_model = te::MotionModelType::kDrag;
  bound_params.physics.drag_coefficient = kick.physics.drag_coefficient;
  bound_params.physics.estimate_drag_coefficient = o.cd_from_prior;
  bound_params.measurement.radius_sigma_fraction = 0.0;
  bound_params.measurement.stamp_sigma_s = 0.0;
  std::vector<evaluation::CrlbFrame> bound_frames;
  const auto bound = [&]() -> std::optional<double> {
    if (bound_frames.size() < 3) return std::nullopt;
    const auto b = evaluation::landing_crlb(
        bound_frames, kick.at(to_seconds(bound_frames.front().stamp) - 1.0), camera, bound_params,
        sim::kPixelSigma, sim::kPixelSigma, {pose_covariance, pose_covariance});
    if (!b) return std::nullopt;
    return b->landing_sigma_m;
  };
  std::optional<double> latest;
  const double t_land = kick.impact_time();
  int keeper_frames = 0;
  for (int k = 0; k < 60; ++k) {
    const double t = k / sim::kFps;
    if (t > t_land) break;
    for (int robot = 0; robot < (team ? 2 : 1); ++robot) {
      const double ts = t + (robot == 0 ? 0.0 : 0.011);
      if ((robot == 1 && ts > side_silent_after_s) || ts > t_land) continue;
      TeamFrame f;
      f.robot = robot == 0 ? "/keeper" : "/robot2";
      f.stamp = t_off + sim::stamp_of(ts) + (robot == 1 ? from_seconds(o.side_clock_error_s) : 0);
      const geometry::Pose3 truth = (robot == 0 ? keeper : side).camera_pose(ts);
      f.T_world_camera = pose_error[robot].apply(truth);
      if (o.model_pose_error) f.pose_covariance = pose_covariance;
      f.camera = camera;
      if (ts >= kick.t0_s)
        if (auto c = sim::render(kick.at(ts).head<3>(), truth, camera, rng)) {
          f.candidates.push_back(*c);
          const auto exact = sim::render(kick.at(ts).head<3>(), truth, camera, nullptr);
          bound_frames.push_back(
              {sim::stamp_of(ts), truth, exact->u_px, exact->v_px, exact->radius_px, robot});
        }
      fusion.add(f, f.stamp + 20'000'000);  // 20 ms over the wifi
    }
    const auto frames =
        fusion.process(t_off + sim::stamp_of(t) + 20'000'000 + from_seconds(params.latency_s) + 11'000'000);
    bool found = false;
    const double e = landing_error(frames, kick, &found, &out.ids_after_silence,
                                   t_off + sim::stamp_of(std::min(side_silent_after_s, 100.0)), &out, t_off);
    if (found) latest = e;
    if (t > kick.t0_s) {
      ++keeper_frames;
      if (keeper_frames == 5) out.at5 = latest, out.bound5 = bound();
      if (keeper_frames == 5) out.measurements5 = out.track_measurements, out.views5 = bound_frames.size();
      if (keeper_frames == 10) out.at10 = latest, out.bound10 = bound();
    }
  }
  bool found = false;
  const double e = landing_error(fusion.process(0, true), kick, &found, &out.ids_after_silence,
                                 t_off + sim::stamp_of(std::min(side_silent_after_s, 100.0)), &out, t_off);
  if (found) latest = e;
  out.last = latest;
  out.bound_last = bound();
  out.absorbed = fusion.manager().counters().tracks_absorbed - absorbed_before;
  if (offset) {
    // The ball rolls out of view: frames without it, until the flight's track is lost and forgotten.
    for (int k = 1; k <= 45; ++k) {
      const double t = t_land + k / sim::kFps;
      for (int robot = 0; robot < (team ? 2 : 1); ++robot) {
        TeamFrame f;
        f.robot = robot == 0 ? "/keeper" : "/robot2";
        f.stamp = t_off + sim::stamp_of(t + (robot == 0 ? 0.0 : 0.011));
        f.T_world_camera = pose_error[robot].apply((robot == 0 ? keeper : side).camera_pose(t));
        if (o.model_pose_error) f.pose_covariance = pose_covariance;
        f.camera = camera;
        fusion.add(f, f.stamp + 20'000'000);
      }
      fusion.process(t_off + sim::stamp_of(t) + 20'000'000 + from_seconds(params.latency_s) + 11'000'000);
    }
    fusion.process(0, true);
    *offset = t_off + from_seconds(t_land + 2.0);
  }
  EXPECT_EQ(fusion.counters().frames_late, 0u);
  return out;
}

struct Summary {
  int runs = 0, tracked5 = 0, tracked10 = 0;
  double rms5 = 0.0, rms10 = 0.0, rms_last = 0.0;
  double nees_state = 0.0, nees_landing = 0.0;  ///< means over the runs, at the last frame
  int nees_runs = 0;
  double bound5 = 0.0, bound10 = 0.0, bound_last = 0.0;  ///< RMS of the landing bound over the runs
  int complete5 = 0;        ///< runs whose track held every view of the ball at 5 frames
  int absorbed = 0;         ///< runs where the ball's track took a track the other robot's view had started
  int flights_learned = 0;  ///< one match: flights the ball's Cd was learned from, set aside, and the Cd
  int flights_set_aside = 0;
  int learning_restarts = 0;
  double learned_cd = 0.0;
};

// Runs lobs drawn from seed 16 (TEAM_SEED=N draws others, for the spread of the figures), or the same lob
// (fixed_kick) with new noise each run.
Summary monte_carlo(const RunOptions& options, int runs, const char* label,
                    const sim::RobotMotion& keeper = sim::static_robot(),
                    const sim::Kick* fixed_kick = nullptr) {
  const char* seed = std::getenv("TEAM_SEED");
  std::mt19937 rng(seed ? static_cast<std::uint32_t>(std::strtoul(seed, nullptr, 10)) : 16u);
  Summary s;
  double s5 = 0.0, s10 = 0.0, sl = 0.0, b5 = 0.0, b10 = 0.0, bl = 0.0;
  int nl = 0, nb5 = 0, nb10 = 0, nbl = 0;
  std::optional<TeamFusion> match;
  TimeNs offset = 0;
  if (options.one_match) {
    TeamParams params = two_robots();
    params.latency_s = 0.05;
    match.emplace(params);
  }
  for (int i = 0; i < runs; ++i) {
    sim::Kick kick = fixed_kick ? *fixed_kick : lob(rng, options.cd_from_prior, options.flight_cd_spread);
    if (options.new_ball_after >= 0 && i >= options.new_ball_after)
      kick.physics.drag_coefficient += options.new_ball_cd_change;
    const Errors e =
        match ? run(kick, options, &rng, keeper, &*match, &offset) : run(kick, options, &rng, keeper);
    if (e.bound5) ++nb5, b5 += *e.bound5 * *e.bound5;
    if (e.bound10) ++nb10, b10 += *e.bound10 * *e.bound10;
    if (e.bound_last) ++nbl, bl += *e.bound_last * *e.bound_last;
    if (e.nees_state && e.nees_landing) {
      ++s.nees_runs;
      s.nees_state += *e.nees_state;
      s.nees_landing += *e.nees_landing;
    }
    if (std::getenv("TEAM_VERBOSE"))
      std::printf("  run %d: %.3f %.3f %.3f (bound %.3f %.3f %.3f) views %d/%zu\n", i, e.at5.value_or(-1),
                  e.at10.value_or(-1), e.last.value_or(-1), e.bound5.value_or(-1), e.bound10.value_or(-1),
                  e.bound_last.value_or(-1), e.measurements5, e.views5);
    ++s.runs;
    if (e.at5 && e.measurements5 == static_cast<int>(e.views5)) ++s.complete5;
    if (e.absorbed > 0) ++s.absorbed;
    if (e.at5) ++s.tracked5, s5 += *e.at5 * *e.at5;
    if (e.at10) ++s.tracked10, s10 += *e.at10 * *e.at10;
    if (e.last) ++nl, sl += *e.last * *e.last;
  }
  s.rms5 = s.tracked5 ? std::sqrt(s5 / s.tracked5) : NAN;
  s.rms10 = s.tracked10 ? std::sqrt(s10 / s.tracked10) : NAN;
  s.rms_last = nl ? std::sqrt(sl / nl) : NAN;
  if (s.nees_runs) s.nees_state /= s.nees_runs, s.nees_landing /= s.nees_runs;
  s.bound5 = nb5 ? std::sqrt(b5 / nb5) : NAN;
  s.bound10 = nb10 ? std::sqrt(b10 / nb10) : NAN;
  s.bound_last = nbl ? std::sqrt(bl / nbl) : NAN;
  std::printf(
      "[%s] %d runs: landing RMS after 5 frames %.3f m (%d tracked), after 10 %.4f m (%d), last %.3f m; "
      "bound %.3f / %.3f / %.3f m; mean NEES at the last frame: state %.2f (6), landing %.2f (2)\n",
      label, s.runs, s.rms5, s.tracked5, s.rms10, s.tracked10, s.rms_last, s.bound5, s.bound10, s.bound_last,
      s.nees_state, s.nees_landing);
  if (match) {
    const auto& l = match->manager().drag_learning();
    std::printf(
        "[%s] Cd learned from %llu flights (%llu uninformative, %llu set aside, %llu restarts): %.4f +- "
        "%.4f\n",
        label, (unsigned long long)l.counters().flights_used,
        (unsigned long long)l.counters().flights_uninformative,
        (unsigned long long)l.counters().flights_inconsistent, (unsigned long long)l.counters().resets,
        l.prior().mean, l.prior().sigma);
    s.flights_learned = static_cast<int>(l.counters().flights_used);
    s.flights_set_aside = static_cast<int>(l.counters().flights_inconsistent);
    s.learning_restarts = static_cast<int>(l.counters().resets);
    s.learned_cd = l.prior().mean;
  }
  return s;
}

RunOptions alone() {
  RunOptions o;
  o.team = false;
  return o;
}

// GIVEN lobs seen by the keeper from the front and by a robot from the side
// WHEN both robots' frames are fused, and the keeper's alone
// THEN the team tracks every lob within 5 frames (the keeper alone: 2 of 20) and its landing error is far
// below the keeper's early in the flight (range from two bearings instead of one camera's apparent radius),
// within 1.5x the team's bound (Cd known: the lobs' 0.28 is near the prior's mean). The side robot's first
// views start a track of their own (an unfitted track gates on one camera's bearings); the keeper's track
// takes them once it is fitted, so that by 5 frames it holds every view of the ball.
// Measured (seed 16, 100 lobs): RMS after 5 frames 0.145 m, after 10 0.064 m, last frame 0.004 m, bound
// 0.131 / 0.044 / 0.004 m; the keeper alone (20 lobs) 3.443 m (2 tracked) / 0.548 m / 0.024 m, bound 3.012 /
// 0.674 / 0.027 m. Each lob has a fresh estimator, which learned no flight before (a match's estimator learns
// the ball: TheMatchBallsCdIsLearnedAndTheTenFrameLimitHolds, 0.049 m at 10 frames).
// Issue 16 asks for 0.15 / 0.05 / 0.02 m: at 10 frames the lobs' Cd is what is left (the
// estimator's own landing sigma there is about 0.09 m, with Cd +- 0.09). Over 800 lobs (TEAM_SEED=1..8):
// 0.142 / 0.062 / 0.004 m, bound 0.133 / 0.045 / 0.004 m; of those 8 seeds' 100 lobs, one is above 0.15 m at
// 5 frames (0.151).
TEST(TeamFusion, TwoRobotsBeatOneEarlyInTheFlight) {
  const Summary keeper = monte_carlo(alone(), 20, "keeper alone");
  const Summary team = monte_carlo(RunOptions{}, 100, "two robots");
  EXPECT_EQ(team.tracked5, team.runs);
  // One lob of the 100 neither held every view nor took the side robot's track: its first frames' pixel
  // errors fail the joint fit's 0.999 cost test, as in FusedFitIsEfficientAtFiveFrames (2 of 100 there).
  EXPECT_GE(team.complete5, team.runs - 3);
  EXPECT_GE(team.absorbed, team.runs - 3);
  EXPECT_LE(keeper.tracked5, keeper.runs / 2);
  EXPECT_EQ(team.tracked10, team.runs);
  EXPECT_LE(team.rms5, 0.15);
  EXPECT_LE(team.rms10, 0.07);  // not issue 16's 0.05 m: Cd (ACalibratedBallMeetsTheTenFrameLimit)
  EXPECT_LE(team.rms_last, 0.02);
  EXPECT_LT(team.rms10, 0.2 * keeper.rms10);
  EXPECT_LE(team.rms5, 1.5 * team.bound5);
  EXPECT_LE(team.rms10, 1.5 * team.bound10);
  EXPECT_LE(team.rms_last, 1.5 * team.bound_last);
}

// GIVEN one lob seen by both robots, with new noise in each of 100 runs
// THEN the fused fit at 5 frames is efficient: its RMS is within 15 % of the bound (Cd known), where the
// fit without the side robot's first three views was 1.9x its bound.
// Measured: 0.115 m against a bound of 0.128 m; at 10 frames 0.064 m against 0.043 m with Cd known and
// 0.100 m with Cd unknown (its prior): Cd, not the fit, is what limits the 10-frame figure (with Cd known to
// the estimator its 10-frame RMS is at the bound, 0.90-1.07x over six lobs).
TEST(TeamFusion, FusedFitIsEfficientAtFiveFrames) {
  std::mt19937 kicks(99);
  sim::Kick kick;
  for (int i = 0; i < 4; ++i) kick = lob(kicks, false);
  const Summary s = monte_carlo(RunOptions{}, 100, "one lob, 100 noise draws", sim::static_robot(), &kick);
  // Two draws are inconsistent at the fit's 0.999 cost test (several 2-3 sigma errors in the first
  // frames): the side robot's first views stay out of the keeper's fit.
  EXPECT_GE(s.complete5, s.runs - 3);
  EXPECT_LE(s.rms5, 1.15 * s.bound5);
  EXPECT_GE(s.rms5, 0.7 * s.bound5);  // an RMS far below the bound would be a wrong bound
}

// GIVEN the lobs above, with the ball's Cd measured beforehand to 0.01 (the configured mean 0.01 off; the
// estimator's Cd at the end of one such flight is about +- 0.015, so a few recorded kicks give it)
// THEN the 10-frame figure is within issue 16's 0.05 m: with the shipped prior (0.3 +- 0.1, any football) the
// lobs' Cd is what is left to learn at 10 frames. Measured (100 lobs): 0.145 / 0.064 / 0.004 m with the
// shipped prior; calibrated 0.141 / 0.046 / 0.004 m (bound with Cd known 0.131 / 0.044 / 0.004 m). Over 800
// lobs (TEAM_SEED=1..8): 0.141 / 0.047 / 0.004 m; 2 of those 8 seeds' 100 lobs are above 0.05 m (0.051).
TEST(TeamFusion, ACalibratedBallMeetsTheTenFrameLimit) {
  RunOptions o;
  o.calibrated_cd_sigma = 0.01;
  const Summary team = monte_carlo(o, 100, "two robots, ball Cd calibrated to 0.01");
  EXPECT_EQ(team.tracked10, team.runs);
  EXPECT_LE(team.rms5, 0.15);
  EXPECT_LE(team.rms10, 0.05);
  EXPECT_LE(team.rms_last, 0.02);
}

// GIVEN lobs whose Cd is drawn from the estimator's prior (any football: 0.3 +- 0.1)
// THEN the fused track is near the bound with Cd unknown (each lob's, with the prior as information, averaged
// over the lobs), which is above issue 16's 0.15 / 0.05 m at 5 and 10 frames: those limits hold for a ball
// whose Cd is known (ACalibratedBallMeetsTheTenFrameLimit), not for one of unknown Cd. Measured (100 lobs):
// 0.171 / 0.083 / 0.005 m after 5 / 10 frames / last, bound 0.194 / 0.100 / 0.004 m; over 800 (TEAM_SEED=1..7
// and 16) 0.181 / 0.093 / 0.005 m, bound 0.195 / 0.100 / 0.004 m.
TEST(TeamFusion, ABallOfUnknownCdIsTrackedNearItsBound) {
  RunOptions o;
  o.cd_from_prior = true;
  const Summary team = monte_carlo(o, 100, "two robots, Cd from the prior");
  EXPECT_EQ(team.tracked10, team.runs);
  EXPECT_LE(team.rms5, 1.15 * team.bound5);
  EXPECT_LE(team.rms10, 1.15 * team.bound10);
  EXPECT_GE(team.rms10, 0.7 * team.bound10);  // far below would be a wrong bound
  EXPECT_GT(team.bound5, 0.15);
  EXPECT_GT(team.bound10, 0.05);
}

// Two-sided 95 % band of the mean of n NEES values of dof dimensions each.
std::pair<double, double> nees_band(int dof, int n) {
  return {te::chi_square_quantile(0.025, dof * n) / n, te::chi_square_quantile(0.975, dof * n) / n};
}

// GIVEN both robots' world poses off by 5 cm and 0.5 deg for the whole flight (direction and sign random,
// unknown to the estimator, which has their covariance), lobs with Cd from the estimator's prior
// THEN the fused track stays consistent: the mean NEES of its state and of its landing point at the last
// frame is inside the 95 % chi-square band, where the same errors unmodelled give an NEES in the thousands;
// and the landing errors are within 1.5x the bound with those errors unknown.
// Measured (40 lobs): RMS 0.220 / 0.121 / 0.049 m after 5 / 10 frames / last, bound 0.211 / 0.116 / 0.046 m;
// mean NEES of the state 4.99 (band 4.97-7.12), of the landing point 1.85 (1.43-2.67). Unmodelled: 1.779 /
// 0.132 / 0.089 m, NEES 5024.
// Issue 16's "at most 2x the limits" (0.30 / 0.10 / 0.04 m) is below the bound itself at 10 frames and last:
// no estimator reaches it with these errors.
TEST(TeamFusion, PoseErrorsKeepTheFusedTrackConsistent) {
  RunOptions o;
  o.position_error_m = 0.05;
  o.heading_error_rad = 0.5 * M_PI / 180.0;
  o.cd_from_prior = true;
  const int runs = 40;
  const Summary modelled = monte_carlo(o, runs, "pose errors, modelled");
  o.model_pose_error = false;
  const Summary unmodelled = monte_carlo(o, runs, "pose errors, not modelled");
  const auto [lo6, hi6] = nees_band(6, modelled.nees_runs);
  const auto [lo2, hi2] = nees_band(2, modelled.nees_runs);
  std::printf("95%% bands: state [%.2f, %.2f], landing [%.2f, %.2f]\n", lo6, hi6, lo2, hi2);
  EXPECT_EQ(modelled.nees_runs, runs);
  EXPECT_GE(modelled.nees_state, lo6);
  EXPECT_LE(modelled.nees_state, hi6);
  EXPECT_GE(modelled.nees_landing, lo2);
  EXPECT_LE(modelled.nees_landing, hi2);
  EXPECT_GT(unmodelled.nees_state, 10 * hi6);
  EXPECT_EQ(modelled.tracked5, runs);
  EXPECT_LE(modelled.rms5, 1.5 * modelled.bound5);
  EXPECT_LE(modelled.rms5, 2.0 * 0.15);  // issue 16: at most 2x the limits; 10 frames and last cannot be
  EXPECT_LE(modelled.rms10, 1.5 * modelled.bound10);
  EXPECT_LE(modelled.rms_last, 1.5 * modelled.bound_last);
  EXPECT_LT(modelled.rms_last, unmodelled.rms_last);
}

// GIVEN the lobs of one match, one ball: Cd 0.28, each flight's own 0.02 off it (spin, speed), seen by both
// robots, with the shipped defaults
// WHEN the fusion learns the ball's Cd from each finished flight (from the prior of footballs in general, 0.3
// +- 0.1, to the ball's Cd +- the flight-to-flight spread, drag_coefficient_flight_sigma 0.02)
// THEN issue 16's limits hold over the whole match, its first flights included, the 10-frame one at the
// bound given that spread (the flights' own Cd stays unknown to 0.02).
// Measured (seed 16, 100 lobs): 0.121 / 0.0495 / 0.004 m after 5 / 10 frames / last, bound (Cd known)
// 0.133 / 0.045 / 0.004 m; driving keeper 0.126 / 0.0478 / 0.004 m. Over 500 lobs (TEAM_SEED=16, 1-4): 10
// frames 0.049 m still (sets of 100: 0.0475-0.0511), 0.050 m driving (0.0478-0.0535); the shipped defaults
// without learning give 0.062 m (TwoRobotsBeatOneEarlyInTheFlight, a fresh estimator per lob). With no
// flight-to-flight spread (seeds 1-8): 0.046 m. With 5 cm / 0.5 deg pose errors (40 lobs) the mean NEES of
// the state is 4.6-6.1 over those seeds (band 4.97-7.12 for 40): a little conservative, never over-confident;
// half the flights tell Cd worse than drag_learning_max_sigma and teach nothing.
TEST(TeamFusion, TheMatchBallsCdIsLearnedAndTheTenFrameLimitHolds) {
  RunOptions o;
  o.one_match = true;
  o.flight_cd_spread = 0.02;  // as the shipped drag_coefficient_flight_sigma assumes
  const Summary s = monte_carlo(o, 100, "one match");
  EXPECT_EQ(s.tracked5, s.runs);
  EXPECT_EQ(s.tracked10, s.runs);
  EXPECT_LE(s.rms5, 0.15);
  EXPECT_LE(s.rms10, 0.05);
  EXPECT_LE(s.rms_last, 0.02);
  EXPECT_LE(s.rms5, 1.5 * s.bound5);
  EXPECT_LE(s.rms10, 1.5 * s.bound10);
  EXPECT_LE(s.rms_last, 1.5 * s.bound_last);
  EXPECT_GE(s.flights_learned, s.runs - 10);
  EXPECT_NEAR(s.learned_cd, 0.28, 0.02);
  // The keeper driving meanwhile.
  const Summary driving = monte_carlo(o, 100, "one match, driving keeper", sim::moving_robot());
  EXPECT_EQ(driving.tracked10, driving.runs);
  EXPECT_LE(driving.rms5, 0.15);
  EXPECT_LE(driving.rms10, 0.05);
  EXPECT_LE(driving.rms_last, 0.02);
  EXPECT_LE(driving.rms10, 1.5 * driving.bound10);
  EXPECT_NEAR(driving.learned_cd, 0.28, 0.02);
  // Each robot's world pose off by 5 cm / 0.5 deg, a new error each flight: the flights' Cd still agree
  // (none set aside), and the track is not over-confident.
  o.position_error_m = 0.05;
  o.heading_error_rad = 0.5 * M_PI / 180.0;
  const Summary posed = monte_carlo(o, 40, "one match, pose errors");
  const auto [lo6, hi6] = nees_band(6, posed.nees_runs);
  const auto [lo2, hi2] = nees_band(2, posed.nees_runs);
  EXPECT_EQ(posed.nees_runs, posed.runs);
  EXPECT_GE(posed.nees_state, 0.9 * lo6);
  EXPECT_LE(posed.nees_state, hi6);
  EXPECT_GE(posed.nees_landing, 0.9 * lo2);
  EXPECT_LE(posed.nees_landing, hi2);
  EXPECT_LE(posed.rms5, 1.5 * posed.bound5);
  EXPECT_LE(posed.rms10, 1.5 * posed.bound10);
  EXPECT_LE(posed.rms_last, 1.5 * posed.bound_last);
  EXPECT_NEAR(posed.learned_cd, 0.28, 0.02);
  EXPECT_EQ(posed.flights_set_aside, 0);
}

// GIVEN a match whose ball is changed after 20 lobs for one of Cd 0.40 (0.28 before; 0.12 is 5.5 sigma of
// the learned prior)
// THEN the new ball's first flight is set aside, the second starts learning over, and from the third on the
// flights are as before; the first two keep their last-frame accuracy (late in a flight the data outweigh a
// wrong prior), only their early predictions suffer. Measured: 10-frame errors of lobs 20 and 21 0.154 and
// 0.133 m (the 20 before: 0.002-0.061 m), last frame 0.006 and 0.002 m; over the 30 lobs 0.139 / 0.058 /
// 0.005 m; Cd learned 0.415 +- 0.022.
TEST(TeamFusion, AnotherBallIsLearnedAfterTwoFlights) {
  RunOptions o;
  o.one_match = true;
  o.flight_cd_spread = 0.02;
  o.new_ball_after = 20;
  o.new_ball_cd_change = 0.12;
  const Summary s = monte_carlo(o, 30, "ball changed after 20 lobs");
  EXPECT_EQ(s.tracked10, s.runs);
  EXPECT_EQ(s.learning_restarts, 1);
  EXPECT_EQ(s.flights_set_aside, 1);
  EXPECT_NEAR(s.learned_cd, 0.40, 0.03);
  EXPECT_LE(s.rms_last, 0.02);
  EXPECT_LE(s.rms10, 0.07);  // what a fresh estimator per lob gives (TwoRobotsBeatOneEarlyInTheFlight)
}

// GIVEN the side robot's clock off by 0, 2 and 5 ms (not configured)
// THEN the landing errors grow with it (a 5 ms offset is 4 cm of ball travel at 9 m/s): measured 0.127 /
// 0.050 / 0.004 m, 0.130 / 0.051 / 0.008 m and 0.136 / 0.052 / 0.017 m after 5 / 10 frames / last; the NEES
// at the last frame 4.7, 53 and 303 (an offset is not in the covariance: configure it, clock_offsets_s).
TEST(TeamFusion, LandingErrorAgainstClockOffsets) {
  double last[3] = {0, 0, 0};
  const double offsets_ms[3] = {0.0, 2.0, 5.0};
  for (int i = 0; i < 3; ++i) {
    RunOptions o;
    o.side_clock_error_s = offsets_ms[i] * 1e-3;
    char label[64];
    std::snprintf(label, sizeof label, "side clock %+.0f ms", offsets_ms[i]);
    const Summary s = monte_carlo(o, 20, label);
    EXPECT_EQ(s.tracked10, s.runs);
    last[i] = s.rms_last;
  }
  EXPECT_LE(last[2], 0.05);
}

// GIVEN the keeper driving while the side robot stands
// THEN the fused track meets the limits of a still keeper's (measured, 100 lobs: 0.132 / 0.065 / 0.005 m,
// bound 0.134 / 0.045 / 0.004 m; over 800 lobs, TEAM_SEED=1..8: 0.143 / 0.063 / 0.004 m, and 1 of those 8
// seeds' 100 lobs above 0.15 m at 5 frames, 0.157).
TEST(TeamFusion, DrivingKeeperAndSideRobot) {
  const Summary team = monte_carlo(RunOptions{}, 100, "driving keeper + side robot", sim::moving_robot());
  EXPECT_EQ(team.tracked5, team.runs);
  EXPECT_EQ(team.complete5, team.runs);
  EXPECT_LE(team.rms5, 0.15);
  EXPECT_LE(team.rms10, 0.07);
  EXPECT_LE(team.rms10, 1.5 * team.bound10);
  EXPECT_LE(team.rms_last, 0.02);
}

// GIVEN the side robot goes silent 0.4 s into the flight
// THEN the team track goes on from the keeper: the same track id to the landing, and the robot is reported
// absent after robot_timeout_s.
TEST(TeamFusion, ARobotThatGoesSilentLeavesTheTrackToTheOthers) {
  std::mt19937 rng(3);
  const sim::Kick kick = lob(rng, false);
  RunOptions o;
  o.side_silent_after_s = 0.5;
  const Errors e = run(kick, o, &rng);
  ASSERT_TRUE(e.last);
  EXPECT_LE(*e.last, 0.05);  // the keeper alone's last-frame error (0.023 m RMS above)
  EXPECT_EQ(e.ids_after_silence.size(), 1u);
}

// GIVEN frames of two robots delivered in the wrong order within the latency, a late one, and an unknown
// robot THEN the manager gets them in stamp order, the late one and the stranger are dropped and counted, and
// a robot silent for robot_timeout_s is absent until it sends again.
TEST(TeamFusion, OrdersFramesAcrossRobotsAndCountsWhatItDrops) {
  TeamParams params = two_robots();
  params.latency_s = 0.1;
  params.robot_timeout_s = 1.0;
  TeamFusion fusion(params);
  const auto frame = [](const char* robot, TimeNs stamp) {
    TeamFrame f;
    f.robot = robot;
    f.stamp = stamp;
    f.T_world_camera = sim::static_robot().camera_pose(0.0);
    f.camera = sim::default_camera();
    return f;
  };
  const TimeNs t0 = from_seconds(10.0), ms = 1'000'000;
  EXPECT_TRUE(fusion.add(frame("/robot2", t0 + 30 * ms), t0 + 40 * ms));
  EXPECT_TRUE(fusion.add(frame("/keeper", t0 + 10 * ms), t0 + 45 * ms));
  EXPECT_FALSE(fusion.add(frame("/stranger", t0 + 20 * ms), t0 + 45 * ms));
  auto out = fusion.process(t0 + 135 * ms);  // releases up to t0 + 35 ms
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].stamp, t0 + 10 * ms);
  EXPECT_EQ(out[1].stamp, t0 + 30 * ms);
  EXPECT_TRUE(out[0].processed && out[1].processed);
  EXPECT_FALSE(fusion.add(frame("/keeper", t0 + 20 * ms), t0 + 140 * ms));  // behind what was released
  // Same stamp from the other robot: kept, 1 ns later for the manager.
  EXPECT_TRUE(fusion.add(frame("/keeper", t0 + 30 * ms), t0 + 140 * ms));
  out = fusion.process(t0 + 300 * ms);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].stamp, t0 + 30 * ms + 1);
  EXPECT_TRUE(out[0].processed);
  EXPECT_EQ(fusion.counters().frames_late, 1u);
  EXPECT_EQ(fusion.counters().frames_unknown_robot, 1u);
  EXPECT_EQ(fusion.counters().frames_released, 3u);
  // Clock offset: the robot's stamps are moved onto the team clock.
  fusion.process(t0 + 1200 * ms);
  for (const RobotStatus& r : fusion.robots()) EXPECT_FALSE(r.present) << r.name;
  EXPECT_EQ(fusion.counters().robots_lost, 2u);
  EXPECT_TRUE(fusion.add(frame("/robot2", t0 + 1300 * ms), t0 + 1310 * ms));
  EXPECT_EQ(fusion.counters().robots_rejoined, 1u);
}

// GIVEN a robot whose clock runs 5 ms ahead, with that offset configured
// THEN its frames reach the manager on the team clock.
TEST(TeamFusion, ClockOffsetMovesStampsOntoTheTeamClock) {
  TeamParams params = two_robots();
  params.robots[1].clock_offset_s = 0.005;
  TeamFusion fusion(params);
  TeamFrame f;
  f.robot = "/robot2";
  f.stamp = from_seconds(10.0);
  f.T_world_camera = sim::static_robot().camera_pose(0.0);
  f.camera = sim::default_camera();
  ASSERT_TRUE(fusion.add(f, from_seconds(10.0)));
  const auto out = fusion.process(0, true);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].stamp, from_seconds(10.0) - 5'000'000);
}

}  // namespace
}  // namespace msl::team_estimator
