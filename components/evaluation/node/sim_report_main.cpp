// sim_report: listens to /ball/tracks and /sim/ball_truth and, at shutdown, prints per flight whether a track
// followed the ball and how far its predicted landing point was from the true one (the run command's result).
// Given the scenario (and its time zero, as robot_sim), it also judges /ball/candidates against the true
// ball's image and prints how many frames after the first detection the track came. The topics are
// parameters: a team deployment judges /team/ball/tracks against one robot's /sim/ball_truth.
#include <msl_msgs/msg/BallCandidateArrayPubSubTypes.h>
#include <msl_msgs/msg/BallStatePubSubTypes.h>
#include <msl_msgs/msg/BallTrackArrayPubSubTypes.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "msl/common/node.hpp"
#include "msl/common/ros_time.hpp"
#include "msl/common/signals.hpp"
#include "msl/evaluation/flight_evaluator.hpp"
#include "msl/scene/scene.hpp"

namespace {

// Whether a candidate lies on the true image of ball `ball` (the rule msl-eval uses too).
bool holds_ball(const msl::scene::SceneSimulator& sim, msl::TimeNs scenario_t,
                const msl_msgs::msg::BallCandidateArray& m, int ball) {
  const auto b = sim.ball(scenario_t, ball);
  const auto pose = sim.camera_pose(scenario_t);
  const auto p = msl::scene::project_sphere(sim.camera(), pose.inverse().transform(b.position_m),
                                            sim.ball_spec(ball).radius_m);
  if (!p) return false;
  for (const auto& c : m.candidates()) {
    const double d = std::hypot(c.u() - p->outline_centre_px.x(), c.v() - p->outline_centre_px.y());
    if (msl::evaluation::detection_on_ball(d, p->outline_radius_px)) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  double match_radius_m = 1.0;
  std::string scenario_path;
  std::int64_t time_zero_ns = 0;
  double time_zero_delay_s = 0.0;
  std::string tracks_topic = msl::topics::kBallTracks.name;
  std::string truth_topic = msl::topics::kBallTruth.name;
  msl::params::ParameterSet params("sim_report");
  params
      .declare("match_radius_m", &match_radius_m,
               "a confirmed track this close to the true ball follows it [m]")
      .range(0.01, 10);
  params.declare("scenario_path", &scenario_path,
                 "scenario YAML for judging /ball/candidates (empty: detections not judged)");
  params.declare("time_zero_ns", &time_zero_ns, "scenario time zero on the stamp clock [ns], as robot_sim")
      .range(0, 9.2e18);  // INT64_MAX is not a double
  params.declare("time_zero_delay_s", &time_zero_delay_s, "added to time_zero_ns [s]").range(0, 3600);
  params.declare("tracks_topic", &tracks_topic, "the tracks judged (under node.namespace)");
  params.declare("truth_topic", &truth_topic, "the ball's ground truth (under node.namespace)");
  double frame_period_s = 0.0;
  params
      .declare(
          "frame_period_s", &frame_period_s,
          "count frames after the kick as camera periods of this length (fused tracks of several cameras); "
          "0 = one per track message [s]")
      .range(0, 1);
  msl::runtime::NodeOptions options;
  std::unique_ptr<msl::scene::SceneSimulator> scene;
  const auto finish = [&] {
    if (scenario_path.empty()) return;
    if (time_zero_ns <= 0)
      throw std::invalid_argument("key 'time_zero_ns': required (> 0) with scenario_path");
    scene = std::make_unique<msl::scene::SceneSimulator>(msl::scene::load_scenario(scenario_path));
  };
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options, finish)) return *code;
  msl::evaluation::FlightEvaluator evaluator(match_radius_m);  // outlive the node whose callbacks use them
  evaluator.count_frames_by_period(msl::from_seconds(frame_period_s));
  const msl::TimeNs time_zero = time_zero_ns + msl::from_seconds(time_zero_delay_s);
  // Per ball: (image stamp, the ball among the candidates).
  std::vector<std::vector<std::pair<msl::TimeNs, bool>>> detections(scene ? scene->ball_count() : 0);
  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });
  node.create_subscription<msl_msgs::msg::BallStatePubSubType>(
      truth_topic, msl::topics::kBallTruth.qos,
      [&](const msl_msgs::msg::BallState& m, const msl::runtime::SampleMeta&) {
        msl::evaluation::TruthSample s;
        s.stamp = msl::runtime::from_ros_time(m.header().stamp());
        s.position = {m.position().x(), m.position().y(), m.position().z()};
        s.velocity = {m.velocity().x(), m.velocity().y(), m.velocity().z()};
        s.in_flight = m.in_flight();
        evaluator.add_truth(s, m.ball_id());
      });
  if (scene) {
    node.create_subscription<msl_msgs::msg::BallCandidateArrayPubSubType>(
        msl::topics::kBallCandidates,
        [&](const msl_msgs::msg::BallCandidateArray& m, const msl::runtime::SampleMeta&) {
          const msl::TimeNs stamp = msl::runtime::from_ros_time(m.header().stamp());
          for (std::size_t b = 0; b < detections.size(); ++b) {
            if (!detections[b].empty() && stamp <= detections[b].back().first) return;
            detections[b].emplace_back(stamp, holds_ball(*scene, stamp - time_zero, m, static_cast<int>(b)));
          }
        });
  }
  node.create_subscription<msl_msgs::msg::BallTrackArrayPubSubType>(
      tracks_topic, msl::topics::kBallTracks.qos,
      [&](const msl_msgs::msg::BallTrackArray& m, const msl::runtime::SampleMeta&) {
        std::vector<msl::evaluation::TrackSample> tracks;
        for (const auto& t : m.tracks()) {
          msl::evaluation::TrackSample s;
          s.id = t.id();
          s.confirmed = t.phase() == msl_msgs::msg::BallTrack_Constants::PHASE_ML ||
                        t.phase() == msl_msgs::msg::BallTrack_Constants::PHASE_EKF;
          s.position = {t.position().x(), t.position().y(), t.position().z()};
          s.has_impact = t.has_impact();
          s.impact = {t.impact_point().x(), t.impact_point().y()};
          tracks.push_back(s);
        }
        evaluator.add_frame(msl::runtime::from_ros_time(m.header().stamp()), tracks);
        node.diagnostics().increment("track_messages");
      });
  node.spin();
  std::printf("sim_report: %llu %s messages\n%s", static_cast<unsigned long long>(evaluator.frames()),
              tracks_topic.c_str(), evaluator.report().c_str());
  if (scene) {
    int n = 0;
    for (const auto& r : evaluator.results(true)) {
      const auto b = static_cast<std::size_t>(r.ball);
      const int first = b < detections.size() ? msl::evaluation::first_detection_frame(detections[b], r) : -1;
      const int from = r.track_id && first > 0 ? r.frames_to_confirm - first + 1 : -1;
      std::printf("flight %d: first detection %d frames after the kick, track %d frames after it\n", ++n,
                  first, from);
    }
  }
  std::fflush(stdout);
  return 0;
}
