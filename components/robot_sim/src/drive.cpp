#include "msl/robot_sim/drive.hpp"

#include <algorithm>
#include <cmath>

namespace msl::robot_sim {

DriveSimulator::DriveSimulator(const DriveProfile& profile) : profile_(profile) {
  if (!(profile_.step_s > 0.0)) profile_.step_s = 0.001;
  cur_.pose = profile_.initial;
  cur_.kicker_rad = profile_.initial_kicker_rad;
  prev_ = cur_;
}

double DriveSimulator::duration_s() const {
  double d = 0.0;
  for (const DriveSegment& s : profile_.segments) d += s.duration_s;
  return d;
}

DriveSegment DriveSimulator::command_at(double t_s) const {
  double start = 0.0;
  for (const DriveSegment& s : profile_.segments) {
    if (t_s < start + s.duration_s) return s;
    start += s.duration_s;
  }
  return profile_.segments.empty() ? DriveSegment{} : profile_.segments.back();
}

void DriveSimulator::step() {
  const double dt = profile_.step_s;
  const DriveSegment cmd = command_at(to_seconds(cur_.t));
  RobotTruth next = cur_;
  next.t = cur_.t + from_seconds(dt);
  const double dv_max = profile_.max_accel_mps2 * dt;
  const double dw_max = profile_.max_yaw_accel_radps2 * dt;
  next.v_mps = cur_.v_mps + std::clamp(cmd.v_mps - cur_.v_mps, -dv_max, dv_max);
  next.omega_radps = cur_.omega_radps + std::clamp(cmd.omega_radps - cur_.omega_radps, -dw_max, dw_max);
  next.accel_mps2 = (next.v_mps - cur_.v_mps) / dt;
  const double v = 0.5 * (cur_.v_mps + next.v_mps);
  const double w = 0.5 * (cur_.omega_radps + next.omega_radps);
  const double th_mid = cur_.pose.theta_rad + 0.5 * w * dt;
  next.pose.x_m += v * std::cos(th_mid) * dt;
  next.pose.y_m += v * std::sin(th_mid) * dt;
  next.pose.theta_rad += w * dt;  // unwrapped
  next.kicker_rad += cmd.kicker_rate_radps * dt;
  const double half_b = 0.5 * profile_.wheel_separation_m;
  next.left_wheel_rad += (v - w * half_b) / profile_.wheel_radius_m * dt;
  next.right_wheel_rad += (v + w * half_b) / profile_.wheel_radius_m * dt;
  next.distance_m += std::abs(v) * dt;
  prev_ = cur_;
  cur_ = next;
}

RobotTruth DriveSimulator::at(TimeNs t) {
  while (cur_.t < t) step();
  if (t >= cur_.t || cur_.t == prev_.t) return cur_;
  const double s =
      std::clamp(static_cast<double>(t - prev_.t) / static_cast<double>(cur_.t - prev_.t), 0.0, 1.0);
  const auto lerp = [s](double a, double b) { return a + s * (b - a); };
  RobotTruth r = cur_;
  r.t = t;
  r.pose.x_m = lerp(prev_.pose.x_m, cur_.pose.x_m);
  r.pose.y_m = lerp(prev_.pose.y_m, cur_.pose.y_m);
  r.pose.theta_rad = lerp(prev_.pose.theta_rad, cur_.pose.theta_rad);
  r.v_mps = lerp(prev_.v_mps, cur_.v_mps);
  r.omega_radps = lerp(prev_.omega_radps, cur_.omega_radps);
  r.kicker_rad = lerp(prev_.kicker_rad, cur_.kicker_rad);
  r.left_wheel_rad = lerp(prev_.left_wheel_rad, cur_.left_wheel_rad);
  r.right_wheel_rad = lerp(prev_.right_wheel_rad, cur_.right_wheel_rad);
  r.distance_m = lerp(prev_.distance_m, cur_.distance_m);
  return r;
}

DriveProfile example_drive_profile() {
  DriveProfile p;
  p.initial = geometry::PlanarPose{-3.0, 1.0, 0.3};
  p.initial_kicker_rad = 0.0;
  // duration, v, omega, kicker rate: 60 s in all, about 45 m of path.
  p.segments = {
      {2.0, 0.0, 0.0, 0.0},    // standing still (bias is observable at once)
      {6.0, 1.2, 0.0, 0.3},    // straight, kicker turning
      {5.0, 1.0, 0.5, -0.3},   // left arc
      {4.0, 0.0, 1.5, 0.0},    // spin in place
      {6.0, 1.5, -0.3, 0.5},   // right arc, fast
      {3.0, 0.0, 0.0, -0.5},   // stop
      {8.0, 0.8, 0.25, 0.2},   // long gentle arc
      {4.0, -0.5, 0.0, 0.0},   // reversing
      {6.0, 1.0, -0.6, -0.4},  // tight right arc
      {5.0, 1.3, 0.1, 0.3},    // straight-ish
      {4.0, 0.0, -1.2, 0.0},   // spin the other way
      {7.0, 0.9, 0.4, -0.2},   // arc
  };
  return p;
}

}  // namespace msl::robot_sim
