#include "nav_fuser_node.hpp"

#include <string>

#include "msl/common/ros_time.hpp"

namespace msl::nav_fuser {

namespace {
constexpr double kConstrained = 1e-9;  // variance of the axes a planar robot does not move along

void set_transform(geometry_msgs::msg::TransformStamped* t, TimeNs stamp, const std::string& parent,
                   const std::string& child, const geometry::Pose3& pose) {
  t->header().stamp(runtime::to_ros_time(stamp));
  t->header().frame_id(parent);
  t->child_frame_id(child);
  t->transform().translation().x(pose.translation.x());
  t->transform().translation().y(pose.translation.y());
  t->transform().translation().z(pose.translation.z());
  t->transform().rotation().x(pose.rotation.x());
  t->transform().rotation().y(pose.rotation.y());
  t->transform().rotation().z(pose.rotation.z());
  t->transform().rotation().w(pose.rotation.w());
}
}  // namespace

nav_msgs::msg::Odometry to_odometry(const NavOutput& o, const FrameParams& frames) {
  nav_msgs::msg::Odometry m;
  m.header().stamp(runtime::to_ros_time(o.stamp));
  m.header().frame_id(frames.world);
  m.child_frame_id(frames.base);
  auto& pose = m.pose().pose();
  pose.position().x(o.state(kX));
  pose.position().y(o.state(kY));
  pose.position().z(0.0);
  const Eigen::Quaterniond& q = o.T_world_base.rotation;
  pose.orientation().x(q.x());
  pose.orientation().y(q.y());
  pose.orientation().z(q.z());
  pose.orientation().w(q.w());
  std::array<double, 36> pc{};
  std::array<double, 36> tc{};
  for (int i : {2, 3, 4}) pc[i * 6 + i] = kConstrained;     // z, roll, pitch
  for (int i : {1, 2, 3, 4}) tc[i * 6 + i] = kConstrained;  // lateral, vertical, roll rate, pitch rate
  const int pose_map[3][2] = {{0, kX}, {1, kY}, {5, kTheta}};
  for (const auto& a : pose_map)
    for (const auto& b : pose_map) pc[a[0] * 6 + b[0]] = o.covariance(a[1], b[1]);
  const int twist_map[2][2] = {{0, kV}, {5, kOmega}};
  for (const auto& a : twist_map)
    for (const auto& b : twist_map) tc[a[0] * 6 + b[0]] = o.covariance(a[1], b[1]);
  m.pose().covariance(pc);
  m.twist().twist().linear().x(o.state(kV));
  m.twist().twist().angular().z(o.state(kOmega));
  m.twist().covariance(tc);
  return m;
}

tf2_msgs::msg::TFMessage to_tf(const NavOutput& o, const geometry::Pose3& T_kicker_camera,
                               const FrameParams& frames) {
  tf2_msgs::msg::TFMessage m;
  m.transforms().resize(3);
  set_transform(&m.transforms()[0], o.stamp, frames.world, frames.base, o.T_world_base);
  set_transform(&m.transforms()[1], o.stamp, frames.base, frames.kicker, o.T_base_kicker);
  set_transform(&m.transforms()[2], o.stamp, frames.kicker, frames.camera, T_kicker_camera);
  return m;
}

std::optional<JointSample> to_joint_sample(const sensor_msgs::msg::JointState& msg,
                                           const JointNameParams& names) {
  const auto& n = msg.name();
  const auto& p = msg.position();
  const auto find = [&](const std::string& name) -> std::optional<double> {
    for (std::size_t i = 0; i < n.size() && i < p.size(); ++i)
      if (n[i] == name) return p[i];
    return std::nullopt;
  };
  const auto left = find(names.left_wheel);
  const auto right = find(names.right_wheel);
  const auto kicker = find(names.kicker);
  if (!left || !right || !kicker) return std::nullopt;
  return JointSample{runtime::from_ros_time(msg.header().stamp()), *left, *right, *kicker};
}

NavFuserNode::NavFuserNode(runtime::Node& node, const NavFuserNodeParams& params)
    : node_(node), params_(params), fuser_(params.core) {
  if (params_.publish_odom)
    odom_pub_ = node_.create_publisher<nav_msgs::msg::OdometryPubSubType>(topics::kOdom);
  if (params_.publish_tf) tf_pub_ = node_.create_publisher<tf2_msgs::msg::TFMessagePubSubType>(topics::kTf);
  node_.create_subscription<sensor_msgs::msg::JointStatePubSubType>(
      topics::kJointStates, [this](const sensor_msgs::msg::JointState& msg, const runtime::SampleMeta&) {
        const auto sample = to_joint_sample(msg, params_.joints);
        if (!sample) {
          ++malformed_joints_;
          return;
        }
        fuser_.add_joints(*sample);
      });
  node_.create_subscription<sensor_msgs::msg::ImuPubSubType>(
      topics::kImu, [this](const sensor_msgs::msg::Imu& msg, const runtime::SampleMeta&) {
        ImuSample s;
        s.stamp = runtime::from_ros_time(msg.header().stamp());
        s.gyro_radps = Eigen::Vector3d(msg.angular_velocity().x(), msg.angular_velocity().y(),
                                       msg.angular_velocity().z());
        s.accel_mps2 = Eigen::Vector3d(msg.linear_acceleration().x(), msg.linear_acceleration().y(),
                                       msg.linear_acceleration().z());
        fuser_.add_imu(s);
      });
  // Fused once both streams' samples of this wake-up are in: drained one topic after the other, a backlog of
  // wheel samples alone would move the reorder window past the IMU samples still waiting in their reader.
  node_.set_drained_callback([this] {
    outputs_.clear();
    fuser_.process(&outputs_);
    publish(outputs_);
  });
  node_.create_timer(1.0, [this] { update_diagnostics(); });
  // Healthy = ready to work (configured and subscribed): a source that starts after its consumers (a player
  // waiting for the pipeline) would otherwise deadlock with them.
  node_.diagnostics().set_status(runtime::Level::kOk,
                                 "ready, waiting for /robot/joint_states and /robot/imu");
}

void NavFuserNode::publish(const std::vector<NavOutput>& outputs) {
  for (const NavOutput& o : outputs) {
    if (odom_pub_) odom_pub_->publish(to_odometry(o, params_.frames));
    if (tf_pub_) tf_pub_->publish(to_tf(o, fuser_.T_kicker_camera(), params_.frames));
  }
}

std::string NavFuserNode::summary() const {
  const NavDiagnostics& d = fuser_.diagnostics();
  return "nav_fuser: received " + std::to_string(d.imu_received) + " imu samples, " +
         std::to_string(d.joints_received) + " joint states; fused " + std::to_string(d.imu_fused) +
         " imu, " + std::to_string(d.joints_fused) + " wheel intervals; rejected " +
         std::to_string(d.rejected_non_finite + d.rejected_stale + d.rejected_out_of_order +
                        d.rejected_time_jump) +
         " (out of order " + std::to_string(d.rejected_out_of_order) + ", stale " +
         std::to_string(d.rejected_stale) + ", time jump " + std::to_string(d.rejected_time_jump) +
         ", non-finite " + std::to_string(d.rejected_non_finite) + "); odom published " +
         std::to_string(odom_pub_ ? odom_pub_->published() : 0);
}

void NavFuserNode::update_diagnostics() {
  const NavDiagnostics& d = fuser_.diagnostics();
  auto& diag = node_.diagnostics();
  const auto set = [&diag](const char* key, std::uint64_t v) { diag.set(key, std::to_string(v)); };
  set("imu_received", d.imu_received);
  set("joints_received", d.joints_received);
  set("imu_fused", d.imu_fused);
  set("joints_fused", d.joints_fused);
  set("rejected_non_finite", d.rejected_non_finite);
  set("rejected_stale", d.rejected_stale);
  set("rejected_out_of_order", d.rejected_out_of_order);
  set("rejected_time_jump", d.rejected_time_jump);
  set("joints_malformed", malformed_joints_);
  set("wheel_gated", d.wheel_gated);
  set("gyro_gated", d.gyro_gated);
  set("wheel_forced", d.wheel_forced);
  set("wheel_at_rest", d.wheel_at_rest);
  set("timeline_resets", d.timeline_resets);
  if (odom_pub_) set("odom_published", odom_pub_->published());
  if (const auto& o = fuser_.latest()) {
    diag.set("x_m", std::to_string(o->state(kX)));
    diag.set("y_m", std::to_string(o->state(kY)));
    diag.set("theta_rad", std::to_string(o->state(kTheta)));
    diag.set("gyro_bias_radps", std::to_string(o->state(kGyroBias)));
    if (d.wheel_gated > last_wheel_gated_)
      diag.set_status(runtime::Level::kWarn, "wheel odometry rejected (slip?): " +
                                                 std::to_string(d.wheel_gated - last_wheel_gated_) +
                                                 " samples");
    else
      diag.set_status(runtime::Level::kOk, "fusing");
  }
  last_wheel_gated_ = d.wheel_gated;
}

}  // namespace msl::nav_fuser
