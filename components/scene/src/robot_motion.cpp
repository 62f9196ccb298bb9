#include "msl/scene/robot_motion.hpp"

#include <algorithm>
#include <cmath>

namespace msl::scene {

RobotMotion::RobotMotion(const RobotMotionSpec& spec, double horizon_s, double gravity_mps2)
    : spec_(spec), gravity_(gravity_mps2) {
  const auto n = static_cast<std::size_t>(std::ceil(horizon_s / dt_)) + 2;
  table_.reserve(n);
  RobotTruth s;
  s.pose = spec.initial_pose;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt_;
    commands(t, &s.v_mps, &s.omega_radps, &s.accel_mps2);
    kicker(t, &s.kicker_rad, &s.kicker_rate_radps);
    table_.push_back(s);
    // Midpoint integration of the unicycle over one step.
    double v, w, a;
    commands(t + 0.5 * dt_, &v, &w, &a);
    const double th_mid = s.pose.theta_rad + 0.5 * w * dt_;
    s.pose.x_m += v * std::cos(th_mid) * dt_;
    s.pose.y_m += v * std::sin(th_mid) * dt_;
    s.pose.theta_rad += w * dt_;
    const double half_b = 0.5 * spec.wheel_separation_m;
    s.left_wheel_rad += (v - w * half_b) / spec.wheel_radius_m * dt_;
    s.right_wheel_rad += (v + w * half_b) / spec.wheel_radius_m * dt_;
  }
}

void RobotMotion::commands(double t_s, double* v, double* omega, double* dv) const {
  double start = 0.0, prev_v = 0.0, prev_w = 0.0;
  *v = *omega = *dv = 0.0;
  const double ramp = spec_.ramp_s;
  const auto blend = [&](double seg_start, double pv, double pw, double tv, double tw) {
    const double u = ramp > 0 ? std::clamp((t_s - seg_start) / ramp, 0.0, 1.0) : 1.0;
    *v = pv + u * (tv - pv);
    *omega = pw + u * (tw - pw);
    *dv = (ramp > 0 && u > 0 && u < 1) ? (tv - pv) / ramp : 0.0;
  };
  for (const DriveSegment& seg : spec_.path) {
    if (t_s < start + seg.duration_s) {
      blend(start, prev_v, prev_w, seg.v_mps, seg.omega_radps);
      return;
    }
    start += seg.duration_s;
    prev_v = seg.v_mps;
    prev_w = seg.omega_radps;
  }
  blend(start, prev_v, prev_w, 0.0, 0.0);  // stop after the path
}

void RobotMotion::kicker(double t_s, double* angle_rad, double* rate_radps) const {
  *rate_radps = 0.0;
  const auto& k = spec_.kicker;
  if (k.empty()) {
    *angle_rad = 0.0;
    return;
  }
  if (t_s <= k.front().time_s) {
    *angle_rad = k.front().angle_rad;
    return;
  }
  for (std::size_t i = 1; i < k.size(); ++i) {
    if (t_s < k[i].time_s) {
      const double span = k[i].time_s - k[i - 1].time_s;
      const double u = (t_s - k[i - 1].time_s) / span;
      const double delta = k[i].angle_rad - k[i - 1].angle_rad;
      *angle_rad = k[i - 1].angle_rad + delta * u * u * (3.0 - 2.0 * u);
      *rate_radps = delta * 6.0 * u * (1.0 - u) / span;
      return;
    }
  }
  *angle_rad = k.back().angle_rad;
}

RobotTruth RobotMotion::truth(TimeNs t) const {
  const double ts = std::clamp(to_seconds(t), 0.0, static_cast<double>(table_.size() - 1) * dt_);
  const auto i = std::min(static_cast<std::size_t>(ts / dt_), table_.size() - 2);
  const double s = ts / dt_ - static_cast<double>(i);
  const RobotTruth& a = table_[i];
  const RobotTruth& b = table_[i + 1];
  RobotTruth out = a;
  out.pose.x_m += s * (b.pose.x_m - a.pose.x_m);
  out.pose.y_m += s * (b.pose.y_m - a.pose.y_m);
  out.pose.theta_rad += s * (b.pose.theta_rad - a.pose.theta_rad);
  out.left_wheel_rad += s * (b.left_wheel_rad - a.left_wheel_rad);
  out.right_wheel_rad += s * (b.right_wheel_rad - a.right_wheel_rad);
  commands(ts, &out.v_mps, &out.omega_radps, &out.accel_mps2);
  kicker(ts, &out.kicker_rad, &out.kicker_rate_radps);
  return out;
}

ImuTruth RobotMotion::imu(TimeNs t) const {
  const RobotTruth r = truth(t);
  ImuTruth m;
  m.angular_velocity_radps = Eigen::Vector3d(0, 0, r.omega_radps);
  m.specific_force_mps2 = Eigen::Vector3d(r.accel_mps2, r.v_mps * r.omega_radps, gravity_);
  return m;
}

}  // namespace msl::scene
