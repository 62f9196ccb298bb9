#include "estimator_node.hpp"

#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <tf2_msgs/msg/TFMessagePubSubTypes.h>

#include <algorithm>
#include <cmath>

#include "msl/common/ros_time.hpp"
#include "msl/trajectory_estimator/measurement.hpp"
#include "track_messages.hpp"

namespace msl::trajectory_estimator {
namespace {

geometry::Pose3 from_rpy(const std::vector<double>& v) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(v[3], Eigen::Vector3d::UnitX());
  return geometry::Pose3(q, Eigen::Vector3d(v[0], v[1], v[2]));
}

}  // namespace

EstimatorNode::EstimatorNode(runtime::Node& node, const EstimatorParams& core,
                             const EstimatorNodeParams& settings)
    : node_(node),
      core_params_(core),
      settings_(settings),
      // Ids from the start time (ms, mod 2^32): a respawned estimator starts past every id its previous
      // process gave out (it made far fewer than 1000 tracks a second), so consumers never see an id twice.
      manager_(core, static_cast<std::uint32_t>(runtime::Node::now() / 1'000'000)),
      marker_model_(core.motion_model, core.physics),
      poses_(geometry::PoseHistoryParams{512, settings.pose_max_gap_s, settings.pose_max_extrapolation_s}),
      camera_in_kicker_(settings.T_kicker_camera ? geometry::pose_from_row_major(*settings.T_kicker_camera)
                                                 : from_rpy(settings.camera_in_kicker)) {
  if (settings_.fallback_intrinsics.size() == 4) {
    const auto& k = settings_.fallback_intrinsics;
    const auto& d = settings_.fallback_distortion;
    camera_ = geometry::PinholeCamera(geometry::CameraIntrinsics{k[0], k[1], k[2], k[3], 640, 480},
                                      geometry::RadTanDistortion{d[0], d[1], d[2], d[3], d[4]});
  }
  tracks_pub_ = node_.create_publisher<msl_msgs::msg::BallTrackArrayPubSubType>(topics::kBallTracks);
  markers_pub_ = node_.create_publisher<visualization_msgs::msg::MarkerArrayPubSubType>(topics::kBallMarkers);
  if (settings_.publish_observations)
    observations_pub_ =
        node_.create_publisher<msl_msgs::msg::BallObservationArrayPubSubType>(topics::kBallObservations);

  node_.create_subscription<sensor_msgs::msg::CameraInfoPubSubType>(
      topics::kCameraInfo, [this](const sensor_msgs::msg::CameraInfo& info, const runtime::SampleMeta&) {
        const std::vector<double> d(info.d().begin(), info.d().end());
        auto checked =
            geometry::camera_from_info(info.width(), info.height(), info.k(), d, info.distortion_model());
        if (!checked.camera) {
          node_.diagnostics().increment("camera_info_rejected");
          node_.log().warn("camera_info ignored: " + checked.reason);
          return;
        }
        const bool first = !camera_;
        camera_ = *checked.camera;
        if (first) node_.log().info("camera model from camera_info: fx " + std::to_string(info.k()[0]));
      });

  if (settings_.pose_source == "tf") {
    node_.create_subscription<tf2_msgs::msg::TFMessagePubSubType>(
        topics::kTf, [this](const tf2_msgs::msg::TFMessage& msg, const runtime::SampleMeta&) {
          std::optional<TimeNs> dynamic_stamp;
          for (const auto& t : msg.transforms()) {
            const auto& tr = t.transform().translation();
            const geometry::Pose3 pose = from_msg(t.transform().rotation(), tr.x(), tr.y(), tr.z());
            if (!pose.is_valid()) {
              node_.diagnostics().increment("tf_rejected_non_finite");
              continue;
            }
            const TimeNs stamp = runtime::from_ros_time(t.header().stamp());
            tf_links_[t.child_frame_id()] = Link{t.header().frame_id(), pose, stamp};
            if (t.header().frame_id() == settings_.world_frame) dynamic_stamp = stamp;
          }
          if (!dynamic_stamp) return;
          if (auto camera = camera_in_world_from_tf()) on_camera_pose(*dynamic_stamp, *camera);
        });
  } else {
    // Paper eq. 1-2: the camera turns with the kicker joint on the base, so /odom alone is not its pose.
    node_.create_subscription<sensor_msgs::msg::JointStatePubSubType>(
        topics::kJointStates, [this](const sensor_msgs::msg::JointState& js, const runtime::SampleMeta&) {
          const auto& names = js.name();
          const auto it = std::find(names.begin(), names.end(), settings_.kicker_joint);
          const std::size_t i = static_cast<std::size_t>(it - names.begin());
          if (it == names.end() || i >= js.position().size() || !std::isfinite(js.position()[i])) return;
          const TimeNs stamp = runtime::from_ros_time(js.header().stamp());
          if (!kicker_.empty() && stamp <= kicker_.back().first) return;  // out of order
          kicker_.emplace_back(stamp, js.position()[i]);
          while (kicker_.size() > 256) kicker_.pop_front();
        });
    node_.create_subscription<nav_msgs::msg::OdometryPubSubType>(
        topics::kOdom, [this](const nav_msgs::msg::Odometry& odom, const runtime::SampleMeta&) {
          const auto& p = odom.pose().pose();
          const geometry::Pose3 base =
              from_msg(p.orientation(), p.position().x(), p.position().y(), p.position().z());
          if (!base.is_valid()) {
            node_.diagnostics().increment("odom_rejected_non_finite");
            return;
          }
          const TimeNs stamp = runtime::from_ros_time(odom.header().stamp());
          const auto kicker = kicker_at(stamp);
          if (!kicker) {
            node_.diagnostics().increment("odom_without_kicker_angle");
            return;
          }
          const geometry::Pose3 base_to_kicker(geometry::yaw_rotation(*kicker), Eigen::Vector3d::Zero());
          on_camera_pose(stamp, base * base_to_kicker * camera_in_kicker_);
        });
  }

  node_.create_subscription<msl_msgs::msg::BallCandidateArrayPubSubType>(
      topics::kBallCandidates, [this](const msl_msgs::msg::BallCandidateArray& msg,
                                      const runtime::SampleMeta&) { on_candidates(msg); });
  // Frames whose pose never comes are processed (and counted as dropped by the core) after max_pose_wait_s.
  node_.create_timer(0.02, [this] { flush(true); });
  node_.diagnostics().set_status(runtime::Level::kOk, "waiting for candidates");
}

std::optional<double> EstimatorNode::kicker_at(TimeNs stamp) const {
  if (kicker_.empty()) return std::nullopt;
  if (stamp <= kicker_.front().first) return kicker_.front().second;
  if (stamp >= kicker_.back().first) {
    if (stamp - kicker_.back().first > from_seconds(0.1)) return std::nullopt;  // joints stopped
    return kicker_.back().second;
  }
  const auto b = std::lower_bound(kicker_.begin(), kicker_.end(), stamp,
                                  [](const std::pair<TimeNs, double>& s, TimeNs t) { return s.first < t; });
  const auto a = b - 1;
  const double s = static_cast<double>(stamp - a->first) / static_cast<double>(b->first - a->first);
  return a->second + s * (b->second - a->second);
}

std::optional<geometry::Pose3> EstimatorNode::camera_in_world_from_tf() const {
  geometry::Pose3 T;  // T_frame_camera, walking up to the world
  std::string frame = settings_.camera_frame;
  for (int hops = 0; hops < 8; ++hops) {
    if (frame == settings_.world_frame) return T;
    auto it = tf_links_.find(frame);
    if (it == tf_links_.end()) return std::nullopt;
    T = it->second.pose * T;
    frame = it->second.parent;
  }
  return std::nullopt;
}

void EstimatorNode::on_camera_pose(TimeNs stamp, const geometry::Pose3& T_world_camera) {
  if (poses_.insert(stamp, T_world_camera) != geometry::PoseInsertStatus::kAccepted)
    node_.diagnostics().increment("poses_rejected");
  flush(false);
}

void EstimatorNode::on_candidates(const msl_msgs::msg::BallCandidateArray& msg) {
  PendingFrame frame;
  frame.stamp = runtime::from_ros_time(msg.header().stamp());
  frame.received = std::chrono::steady_clock::now();
  frame.candidates.reserve(msg.candidates().size());
  for (const auto& c : msg.candidates()) {
    // Non-finite values go to the core, which counts and drops them.
    frame.candidates.push_back(
        BallCandidate{c.u(), c.v(), c.radius(), c.centre_sigma(), c.radius_sigma(), c.score()});
  }
  node_.diagnostics().increment("frames_received");
  node_.diagnostics().increment("frames_missed", gaps_.add(frame.stamp));
  pending_.push_back(std::move(frame));
  // Bounded: a stalled pose source must not grow the queue without limit.
  while (pending_.size() > 64) {
    process(pending_.front());
    pending_.pop_front();
  }
  flush(false);
}

void EstimatorNode::flush(bool force_old) {
  const auto now = std::chrono::steady_clock::now();
  const auto wait = std::chrono::duration<double>(settings_.max_pose_wait_s);
  while (!pending_.empty()) {
    const PendingFrame& f = pending_.front();
    const auto newest = poses_.newest_stamp();
    // pose_lead_s > 0 trades pose accuracy for latency: extrapolating from the two newest poses amplifies
    // their noise (moving_lob: landing error at 10 frames 0.038 -> 0.06 m with 15 ms), so the default waits.
    const TimeNs lead = from_seconds(std::min(settings_.pose_lead_s, settings_.pose_max_extrapolation_s));
    const bool pose_ready = newest && *newest >= f.stamp - lead;
    if (!pose_ready && !(force_old && now - f.received >= wait)) break;
    process(f);
    pending_.pop_front();
  }
}

void EstimatorNode::process(const PendingFrame& frame) {
  if (!camera_) {
    node_.diagnostics().increment("frames_dropped_no_camera_info");
    return;
  }
  const FrameOutput out = manager_.process_frame(frame.stamp, poses_, *camera_, frame.candidates);
  publish(out);
  if (out.processed && observations_pub_) publish_observations(frame);
  update_diagnostics();
}

void EstimatorNode::publish(const FrameOutput& out) {
  if (!out.processed) return;
  msl_msgs::msg::BallTrackArray tracks;
  visualization_msgs::msg::MarkerArray markers;
  track_messages(out, settings_.world_frame, marker_model_, core_params_, settings_.marker_points, &tracks,
                 &markers);
  tracks_pub_->publish(tracks);
  markers_pub_->publish(markers);
}

void EstimatorNode::publish_observations(const PendingFrame& frame) {
  const auto pose = poses_.lookup(frame.stamp);
  if (!pose) return;
  msl_msgs::msg::BallObservationArray msg;
  msg.header().stamp(runtime::to_ros_time(frame.stamp));
  msg.header().frame_id(settings_.world_frame);
  msg.robot_id(node_.options().ns);
  msg.camera_frame(settings_.camera_frame);
  auto& p = msg.camera_pose().pose();
  p.position(point(pose->translation.x(), pose->translation.y(), pose->translation.z()));
  const Eigen::Quaterniond& q = pose->rotation;
  p.orientation().w(q.w());
  p.orientation().x(q.x());
  p.orientation().y(q.y());
  p.orientation().z(q.z());
  const MeasurementParams& mp = core_params_.measurement;
  const ObservationPoseSigmas sigmas = observation_pose_sigmas(settings_, mp);
  const double sp = sigmas.position_m, sh = sigmas.heading_rad;
  auto& cov = msg.camera_pose().covariance();
  cov.fill(0.0);
  for (int i = 0; i < 3; ++i) cov[7 * i] = sp * sp;
  cov[7 * 5] = sh * sh;  // rotation about world z; roll and pitch come from the mount, known to the robot
  for (const BallCandidate& c : frame.candidates) {
    const MeasurementResult r =
        make_measurement(c, frame.stamp, *camera_, *pose, mp, core_params_.physics.ball_radius_m);
    if (!r.measurement) continue;
    const Measurement& m = *r.measurement;
    const double el = m.z(1), az = m.z(2);
    msl_msgs::msg::BallObservation o;
    o.bearing().x(std::cos(el) * std::cos(az));
    o.bearing().y(std::cos(el) * std::sin(az));
    o.bearing().z(std::sin(el));
    // Per axis: the mean of the elevation and the (cos-scaled) azimuth variances.
    o.bearing_sigma(std::sqrt(0.5 * (m.covariance(1, 1) + std::pow(std::cos(el), 2) * m.covariance(2, 2))));
    o.range(m.z(0));
    o.range_sigma(std::sqrt(m.covariance(0, 0)));
    o.u(c.u_px);
    o.v(c.v_px);
    o.radius(c.radius_px);
    o.centre_sigma(c.sigma_center_px);
    o.radius_sigma(c.sigma_radius_px);
    o.score(c.score);
    msg.observations().push_back(o);
  }
  observations_pub_->publish(msg);
}

std::string EstimatorNode::summary() const {
  const ManagerCounters& c = manager_.counters();
  return "frames " + std::to_string(c.frames_processed) + " processed, " +
         std::to_string(c.frames_dropped_no_pose) + " without pose, " +
         std::to_string(c.frames_dropped_out_of_order) + " out of order, " +
         std::to_string(node_.diagnostics().counter("frames_missed")) + " missed; candidates " +
         std::to_string(c.candidates_in) + "; tracks " + std::to_string(c.tracks_created) + " created, " +
         std::to_string(c.tracks_confirmed) + " confirmed; rejected " +
         std::to_string(c.tracks_rejected_outside_field) + " outside field, " +
         std::to_string(c.tracks_rejected_static) + " static, " +
         std::to_string(c.tracks_rejected_moves_with_camera) + " moving with the camera, " +
         std::to_string(c.tracks_rejected_not_ballistic) + " not ballistic; poses rejected " +
         std::to_string(node_.diagnostics().counter("poses_rejected")) + "; " +
         describe(manager_.drag_learning());
}

void EstimatorNode::update_diagnostics() {
  auto& d = node_.diagnostics();
  const ManagerCounters& c = manager_.counters();
  d.set("frames_processed", std::to_string(c.frames_processed));
  d.set("frames_dropped_no_pose", std::to_string(c.frames_dropped_no_pose));
  d.set("frames_dropped_out_of_order", std::to_string(c.frames_dropped_out_of_order));
  d.set("candidates_in", std::to_string(c.candidates_in));
  d.set("candidates_rejected_non_finite", std::to_string(c.candidates_non_finite));
  d.set("candidates_rejected_bad_radius", std::to_string(c.candidates_bad_radius));
  d.set("candidates_over_limit", std::to_string(c.candidates_over_limit));
  d.set("tracks_created", std::to_string(c.tracks_created));
  d.set("tracks_confirmed", std::to_string(c.tracks_confirmed));
  d.set("tracks_rejected_outside_field", std::to_string(c.tracks_rejected_outside_field));
  d.set("tracks_rejected_static", std::to_string(c.tracks_rejected_static));
  d.set("tracks_rejected_moves_with_camera", std::to_string(c.tracks_rejected_moves_with_camera));
  d.set("tracks_rejected_not_ballistic", std::to_string(c.tracks_rejected_not_ballistic));
  d.set("tracks_live", std::to_string(manager_.track_count()));
  d.set("ekf_updates", std::to_string(c.ekf_updates));
  d.set("ml_fits", std::to_string(c.ml_fits));
  d.set("drag_coefficient", describe(manager_.drag_learning()));
  d.set_status(runtime::Level::kOk, "tracking");
}

}  // namespace msl::trajectory_estimator
