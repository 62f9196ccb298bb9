#include "team_node.hpp"

#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>

#include <algorithm>
#include <stdexcept>

#include "msl/common/ros_time.hpp"
#include "track_messages.hpp"

namespace msl::team_estimator {

namespace te = trajectory_estimator;

TeamNode::TeamNode(runtime::Node& node, const te::EstimatorParams& core, const TeamNodeParams& settings)
    : node_(node),
      core_(core),
      settings_(settings),
      // Ids from the start time, as the robots' estimators number theirs (see EstimatorNode).
      fusion_(team_params(settings, core), static_cast<std::uint32_t>(runtime::Node::now() / 1'000'000)),
      marker_model_(core.motion_model, core.physics) {
  tracks_pub_ = node_.create_publisher<msl_msgs::msg::BallTrackArrayPubSubType>(topics::kTeamBallTracks);
  markers_pub_ =
      node_.create_publisher<visualization_msgs::msg::MarkerArrayPubSubType>(topics::kTeamBallMarkers);
  for (const std::string& robot : settings_.robots) {
    node_.create_subscription<sensor_msgs::msg::CameraInfoPubSubType>(
        qualified_name(robot, topics::kCameraInfo.name), topics::kCameraInfo.qos,
        [this, robot](const sensor_msgs::msg::CameraInfo& info, const runtime::SampleMeta&) {
          const std::vector<double> d(info.d().begin(), info.d().end());
          auto checked =
              geometry::camera_from_info(info.width(), info.height(), info.k(), d, info.distortion_model());
          if (!checked.camera) {
            node_.diagnostics().increment("camera_info_rejected");
            node_.log().warn(robot + ": camera_info ignored: " + checked.reason);
            return;
          }
          if (!cameras_.count(robot)) node_.log().info(robot + ": camera model from camera_info");
          cameras_.insert_or_assign(robot, *checked.camera);
        });
    node_.create_subscription<msl_msgs::msg::BallObservationArrayPubSubType>(
        qualified_name(robot, topics::kBallObservations.name), topics::kBallObservations.qos,
        [this, robot](const msl_msgs::msg::BallObservationArray& msg, const runtime::SampleMeta&) {
          on_observations(robot, msg);
        });
  }
  // A stream that stops leaves frames queued: released once nothing came for the latency.
  node_.create_timer(0.02, [this] {
    if (std::chrono::steady_clock::now() - last_arrival_ > std::chrono::duration<double>(settings_.latency_s))
      release(true);
  });
  node_.diagnostics().set_status(runtime::Level::kOk, "waiting for observations");
}

void TeamNode::on_observations(const std::string& robot, const msl_msgs::msg::BallObservationArray& msg) {
  node_.diagnostics().increment("frames_received");
  const auto camera = cameras_.find(robot);
  if (camera == cameras_.end()) {
    node_.diagnostics().increment("frames_dropped_no_camera_info");
    return;
  }
  const auto& p = msg.camera_pose().pose();
  TeamFrame f;
  f.robot = robot;
  f.stamp = runtime::from_ros_time(msg.header().stamp());
  f.T_world_camera = te::from_msg(p.orientation(), p.position().x(), p.position().y(), p.position().z());
  if (!f.T_world_camera.is_valid()) {
    node_.diagnostics().increment("frames_rejected_bad_pose");
    return;
  }
  f.camera = camera->second;
  // [x, y, yaw] of the row-major 6x6 (x, y, z, rot x, rot y, rot z): the robot's self-localisation.
  const auto& cov = msg.camera_pose().covariance();
  const int axes[3] = {0, 1, 5};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f.pose_covariance(i, j) = cov[6 * axes[i] + axes[j]];
  if (!f.pose_covariance.allFinite() || (f.pose_covariance.diagonal().array() < 0.0).any()) {
    node_.diagnostics().increment("frames_pose_covariance_ignored");
    f.pose_covariance.setZero();
  }
  for (const auto& o : msg.observations())  // non-finite values: the core counts and drops them
    f.candidates.push_back(
        te::BallCandidate{o.u(), o.v(), o.radius(), o.centre_sigma(), o.radius_sigma(), o.score()});
  const TimeNs stamp = f.stamp;
  if (!newest_ || stamp > *newest_) newest_ = stamp;
  last_arrival_ = std::chrono::steady_clock::now();
  if (!fusion_.add(std::move(f), *newest_)) node_.diagnostics().increment("frames_refused");
  release(false);
}

void TeamNode::release(bool flush) {
  if (!newest_) return;
  for (const te::FrameOutput& out : fusion_.process(*newest_, flush)) publish(out);
  auto& d = node_.diagnostics();
  const TeamCounters& c = fusion_.counters();
  d.set("frames_released", std::to_string(c.frames_released));
  d.set("frames_late", std::to_string(c.frames_late));
  d.set("robots_lost", std::to_string(c.robots_lost));
  d.set("robots_rejoined", std::to_string(c.robots_rejoined));
  int present = 0;
  for (const RobotStatus& r : fusion_.robots()) present += r.present;
  d.set("robots_present", std::to_string(present));
  d.set("drag_coefficient", te::describe(fusion_.manager().drag_learning()));
  d.set_status(present > 0 ? runtime::Level::kOk : runtime::Level::kWarn,
               present > 0 ? "fusing " + std::to_string(present) + " robots" : "no robot sends observations");
}

void TeamNode::publish(const te::FrameOutput& out) {
  if (!out.processed) return;
  msl_msgs::msg::BallTrackArray tracks;
  visualization_msgs::msg::MarkerArray markers;
  te::track_messages(out, settings_.world_frame, marker_model_, core_, settings_.marker_points, &tracks,
                     &markers);
  tracks_pub_->publish(tracks);
  markers_pub_->publish(markers);
}

std::string TeamNode::summary() const {
  const TeamCounters& c = fusion_.counters();
  const te::ManagerCounters& m = fusion_.manager().counters();
  std::string robots;
  for (const RobotStatus& r : fusion_.robots())
    robots += (robots.empty() ? "" : ", ") + r.name + " " + std::to_string(r.frames);
  return "frames " + std::to_string(c.frames_in) + " in, " + std::to_string(c.frames_released) + " fused (" +
         robots + "), " + std::to_string(c.frames_late) + " late, " +
         std::to_string(node_.diagnostics().counter("frames_dropped_no_camera_info")) +
         " before camera_info; tracks " + std::to_string(m.tracks_created) + " created, " +
         std::to_string(m.tracks_confirmed) + " confirmed; robots lost " + std::to_string(c.robots_lost) +
         ", rejoined " + std::to_string(c.robots_rejoined) + "; " +
         te::describe(fusion_.manager().drag_learning());
}

}  // namespace msl::team_estimator
