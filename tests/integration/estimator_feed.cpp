// Real-DDS test of msl_trajectory_estimator: this process plays a seeded lob seen by a static robot
// (camera_info, /tf at 200 Hz, /ball/candidates at 30 fps, plus one static distractor) in real time, listens
// to /ball/tracks and judges them against the true trajectory. Exit 0 when a track confirms within
// max_frames_to_track frames of the first detection, the last prediction before impact lands within
// max_landing_error_m, and the distractor never confirms.
#include <msl_msgs/msg/BallCandidateArrayPubSubTypes.h>
#include <msl_msgs/msg/BallTrackArrayPubSubTypes.h>
#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <tf2_msgs/msg/TFMessagePubSubTypes.h>

#include <cstdio>
#include <map>
#include <random>
#include <thread>

#include "msl/common/node.hpp"
#include "msl/common/ros_time.hpp"
#include "msl/common/signals.hpp"
#include "scene_sim.hpp"

namespace te = msl::trajectory_estimator;
using msl::TimeNs;

namespace {

struct FeedParams {
  int seed = 7;
  int max_frames_to_track = 12;
  double max_landing_error_m = 0.15;
  double match_timeout_s = 10.0;
  int subscribers = 1;  // readers each published topic needs before the lob starts (estimator, recorder, ...)
};

geometry_msgs::msg::TransformStamped transform(const std::string& parent, const std::string& child,
                                               TimeNs stamp, const msl::geometry::Pose3& pose) {
  geometry_msgs::msg::TransformStamped t;
  t.header().stamp(msl::runtime::to_ros_time(stamp));
  t.header().frame_id(parent);
  t.child_frame_id(child);
  t.transform().translation().x(pose.translation.x());
  t.transform().translation().y(pose.translation.y());
  t.transform().translation().z(pose.translation.z());
  t.transform().rotation().x(pose.rotation.x());
  t.transform().rotation().y(pose.rotation.y());
  t.transform().rotation().z(pose.rotation.z());
  t.transform().rotation().w(pose.rotation.w());
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  FeedParams p;
  msl::params::ParameterSet params("estimator_feed");
  params.declare("seed", &p.seed, "random seed of the lob and the pixel noise");
  params.declare("max_frames_to_track", &p.max_frames_to_track,
                 "frames from first detection to a confirmed track");
  params.declare("max_landing_error_m", &p.max_landing_error_m, "landing error of the last prediction [m]");
  params.declare("match_timeout_s", &p.match_timeout_s, "wait for the estimator to match [s]");
  params.declare("subscribers", &p.subscribers, "matched readers per topic to wait for before the lob")
      .range(1, 16);
  msl::runtime::NodeOptions options;
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options)) return *code;
  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });

  auto info_pub = node.create_publisher<sensor_msgs::msg::CameraInfoPubSubType>(msl::topics::kCameraInfo);
  auto tf_pub = node.create_publisher<tf2_msgs::msg::TFMessagePubSubType>(msl::topics::kTf);
  auto cand_pub =
      node.create_publisher<msl_msgs::msg::BallCandidateArrayPubSubType>(msl::topics::kBallCandidates);

  // Track id -> first frame index it was published in ml/ekf phase; last impact prediction per id.
  std::map<std::uint32_t, int> confirmed_at;
  std::map<std::uint32_t, Eigen::Vector2d> last_impact;
  std::map<std::uint32_t, Eigen::Vector2d> first_position;
  int frame_index = -1;
  std::uint64_t track_messages = 0;
  node.create_subscription<msl_msgs::msg::BallTrackArrayPubSubType>(
      msl::topics::kBallTracks,
      [&](const msl_msgs::msg::BallTrackArray& msg, const msl::runtime::SampleMeta&) {
        ++track_messages;
        for (const auto& t : msg.tracks()) {
          if (t.phase() != msl_msgs::msg::BallTrack_Constants::PHASE_ML &&
              t.phase() != msl_msgs::msg::BallTrack_Constants::PHASE_EKF)
            continue;
          confirmed_at.emplace(t.id(), frame_index);
          first_position.emplace(t.id(), Eigen::Vector2d(t.position().x(), t.position().y()));
          if (t.has_impact())
            last_impact[t.id()] = Eigen::Vector2d(t.impact_point().x(), t.impact_point().y());
        }
      });

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(p.match_timeout_s);
  const int n = p.subscribers;
  while (node.ok() && (tf_pub->matched() < n || cand_pub->matched() < n || info_pub->matched() < n)) {
    if (std::chrono::steady_clock::now() > deadline) {
      std::fprintf(stderr, "estimator_feed: the estimator did not match within %.0f s\n", p.match_timeout_s);
      return 1;
    }
    node.spin_once(std::chrono::milliseconds(10));
  }

  const auto camera = te::sim::default_camera();
  sensor_msgs::msg::CameraInfo info;
  info.header().frame_id("camera");
  info.width(640);
  info.height(480);
  info.distortion_model("plumb_bob");
  const auto& k = camera.intrinsics();
  const auto& d = camera.distortion();
  info.d({d.k1, d.k2, d.p1, d.p2, d.k3});
  info.k({k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1});
  info_pub->publish(info);

  std::mt19937 rng(static_cast<unsigned>(p.seed));
  const te::sim::RobotMotion robot = te::sim::static_robot();
  const te::sim::Kick kick = te::sim::random_lob(rng);
  const double kick_s = 0.5;  // scene time of the kick; frames before it show only the distractor
  const double end_s = kick_s + kick.impact_time() - kick.t0_s + 0.3;
  const Eigen::Vector3d distractor(-12.5, 4.0, 0.3);  // an orange object in the audience
  const TimeNs t0 = msl::runtime::Node::now();
  const auto wall0 = std::chrono::steady_clock::now();

  int first_detection = -1;
  std::map<std::uint32_t, Eigen::Vector2d> impact_at_last_frame;
  int next_frame = 0, next_tf = 0;
  while (node.ok()) {
    const double t_frame = next_frame / te::sim::kFps, t_tf = next_tf / 200.0;
    const double t_next = std::min(t_frame, t_tf);
    if (t_next > end_s + 0.5) break;
    std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(t_next));
    const TimeNs stamp = t0 + msl::from_seconds(t_next);
    if (t_tf <= t_frame) {
      const auto base = robot.robot_at(t_tf);
      tf2_msgs::msg::TFMessage tf;
      tf.transforms().push_back(transform("world", "base_link", stamp,
                                          msl::geometry::Pose3(msl::geometry::yaw_rotation(base.theta_rad),
                                                               Eigen::Vector3d(base.x_m, base.y_m, 0))));
      tf.transforms().push_back(transform(
          "base_link", "kicker", stamp,
          msl::geometry::Pose3(msl::geometry::yaw_rotation(robot.kicker_at(t_tf)), Eigen::Vector3d::Zero())));
      tf.transforms().push_back(transform("kicker", "camera", stamp, robot.mount));
      tf_pub->publish(tf);
      ++next_tf;
    } else {
      frame_index = next_frame;
      const auto pose = robot.camera_pose(t_frame);
      msl_msgs::msg::BallCandidateArray cands;
      cands.header().stamp(msl::runtime::to_ros_time(stamp));
      cands.header().frame_id("camera");
      cands.camera_id("cam0");
      cands.frame_index(static_cast<std::uint64_t>(next_frame));
      auto add = [&](const te::BallCandidate& c) {
        msl_msgs::msg::BallCandidate m;
        m.u(c.u_px);
        m.v(c.v_px);
        m.radius(c.radius_px);
        m.centre_sigma(te::sim::kPixelSigma);
        m.radius_sigma(te::sim::kPixelSigma);
        m.score(1.0);
        cands.candidates().push_back(m);
      };
      if (auto c = te::sim::render(distractor, pose, camera, &rng)) add(*c);
      const double flight_s = t_frame - kick_s + kick.t0_s;
      if (t_frame >= kick_s && flight_s < kick.impact_time()) {
        if (auto c = te::sim::render(kick.at(flight_s).head<3>(), pose, camera, &rng)) {
          add(*c);
          if (first_detection < 0) first_detection = next_frame;
          impact_at_last_frame = last_impact;
        }
      }
      cand_pub->publish(cands);
      ++next_frame;
    }
    node.spin_once(std::chrono::nanoseconds(0));
  }
  for (int i = 0; i < 20 && node.ok(); ++i) node.spin_once(std::chrono::milliseconds(10));

  // Judge: the ball's track is the one first seen near the kick point; every other confirmed track is a
  // failure.
  const Eigen::Vector2d true_impact = kick.impact_point();
  int ball_tracks = 0, other_tracks = 0, frames_to_track = -1;
  double landing_error = -1;
  for (const auto& [id, frame] : confirmed_at) {
    if ((first_position[id] - kick.x0.head<2>()).norm() < 3.0) {
      ++ball_tracks;
      frames_to_track = frame - first_detection;
      if (auto it = impact_at_last_frame.find(id); it != impact_at_last_frame.end())
        landing_error = (it->second - true_impact).norm();
    } else {
      ++other_tracks;
    }
  }
  std::printf(
      "estimator_feed: %llu track messages, ball tracks %d, other confirmed tracks %d, "
      "frames from first detection to confirmed %d, landing error at the last frame before impact %.3f m\n",
      static_cast<unsigned long long>(track_messages), ball_tracks, other_tracks, frames_to_track,
      landing_error);
  const bool ok = ball_tracks == 1 && other_tracks == 0 && frames_to_track >= 0 &&
                  frames_to_track <= p.max_frames_to_track && landing_error >= 0 &&
                  landing_error <= p.max_landing_error_m;
  return ok ? 0 : 1;
}
