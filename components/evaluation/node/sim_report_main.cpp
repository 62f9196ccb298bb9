// sim_report: listens to /ball/tracks and /sim/ball_truth and, at shutdown, prints per flight whether a track
// followed the ball and how far its predicted landing point was from the true one (the run command's result).
#include <msl_msgs/msg/BallStatePubSubTypes.h>
#include <msl_msgs/msg/BallTrackArrayPubSubTypes.h>

#include <cstdio>

#include "msl/common/node.hpp"
#include "msl/common/ros_time.hpp"
#include "msl/common/signals.hpp"
#include "msl/evaluation/flight_evaluator.hpp"

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  double match_radius_m = 1.0;
  msl::params::ParameterSet params("sim_report");
  params
      .declare("match_radius_m", &match_radius_m,
               "a confirmed track this close to the true ball follows it [m]")
      .range(0.01, 10);
  msl::runtime::NodeOptions options;
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options)) return *code;
  msl::evaluation::FlightEvaluator evaluator(match_radius_m);  // outlives the node whose callbacks use it
  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });
  node.create_subscription<msl_msgs::msg::BallStatePubSubType>(
      msl::topics::kBallTruth, [&](const msl_msgs::msg::BallState& m, const msl::runtime::SampleMeta&) {
        msl::evaluation::TruthSample s;
        s.stamp = msl::runtime::from_ros_time(m.header().stamp());
        s.position = {m.position().x(), m.position().y(), m.position().z()};
        s.velocity = {m.velocity().x(), m.velocity().y(), m.velocity().z()};
        s.in_flight = m.in_flight();
        evaluator.add_truth(s);
      });
  node.create_subscription<msl_msgs::msg::BallTrackArrayPubSubType>(
      msl::topics::kBallTracks, [&](const msl_msgs::msg::BallTrackArray& m, const msl::runtime::SampleMeta&) {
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
  std::printf("sim_report: %llu /ball/tracks messages\n%s",
              static_cast<unsigned long long>(evaluator.frames()), evaluator.report().c_str());
  std::fflush(stdout);
  return 0;
}
