#include "msl/scene/ball_physics.hpp"

#include <algorithm>
#include <cmath>

namespace msl::scene {

BallSimulator::BallSimulator(const BallSpec& ball, const PhysicsSpec& physics, std::vector<Kick> kicks,
                             double horizon_s)
    : ball_(ball), physics_(physics), horizon_s_(horizon_s), dt_(physics.step_s) {
  const double area = M_PI * ball.radius_m * ball.radius_m;
  k_drag_ = 0.5 * physics.air_density_kgpm3 * physics.drag_coefficient * area / physics.ball_mass_kg;
  std::sort(kicks.begin(), kicks.end(), [](const Kick& a, const Kick& b) { return a.time_s < b.time_s; });
  const auto n = static_cast<std::size_t>(std::ceil(horizon_s / dt_)) + 2;
  samples_.reserve(n);
  kick_after_.assign(n, 0);
  BallState s;
  s.position_m = ball.initial_position_m;
  s.position_m.z() = std::max(s.position_m.z(), ball.radius_m);
  std::size_t next_kick = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt_;
    // A kick at time tk takes effect from the first sample at or after tk (rounded to the step).
    while (next_kick < kicks.size() && kicks[next_kick].time_s <= t + 0.5 * dt_) {
      s.position_m = kicks[next_kick].position_m;
      s.velocity_mps = kicks[next_kick].velocity_mps;
      s.phase = BallState::Phase::kFlight;
      s.bounces = 0;
      if (i > 0) kick_after_[i - 1] = 1;
      ++next_kick;
    }
    samples_.push_back(s);
    step(&s, dt_);
  }
}

void BallSimulator::step(BallState* s, double dt) const {
  const double g = physics_.gravity_mps2;
  const double r = ball_.radius_m;
  if (s->phase == BallState::Phase::kRest) return;
  if (s->phase == BallState::Phase::kRolling) {
    Eigen::Vector3d v = s->velocity_mps;
    v.z() = 0.0;
    const double speed = v.norm();
    const double decel = physics_.rolling_friction * g + k_drag_ * speed * speed;
    if (speed <= decel * dt) {
      s->position_m += 0.5 * v * dt;
      s->velocity_mps.setZero();
      s->phase = BallState::Phase::kRest;
    } else {
      const Eigen::Vector3d v1 = v * (1.0 - decel * dt / speed);
      s->position_m += 0.5 * (v + v1) * dt;
      s->velocity_mps = v1;
    }
    s->position_m.z() = r;
    return;
  }
  // Flight: RK4 on p' = v, v' = -g z - k |v| v.
  const auto accel = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d {
    return Eigen::Vector3d(0, 0, -g) - k_drag_ * v.norm() * v;
  };
  const Eigen::Vector3d p0 = s->position_m, v0 = s->velocity_mps;
  const Eigen::Vector3d a1 = accel(v0);
  const Eigen::Vector3d v2 = v0 + 0.5 * dt * a1, a2 = accel(v2);
  const Eigen::Vector3d v3 = v0 + 0.5 * dt * a2, a3 = accel(v3);
  const Eigen::Vector3d v4 = v0 + dt * a3, a4 = accel(v4);
  Eigen::Vector3d p = p0 + dt / 6.0 * (v0 + 2 * v2 + 2 * v3 + v4);
  Eigen::Vector3d v = v0 + dt / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
  if (p.z() < r && v.z() < 0.0) {
    // Bounce: mirror the penetration, scale the velocities.
    p.z() = r + (r - p.z()) * physics_.restitution;
    v.z() = -v.z() * physics_.restitution;
    v.x() *= physics_.bounce_friction;
    v.y() *= physics_.bounce_friction;
    ++s->bounces;
    if (v.z() < physics_.min_bounce_speed_mps) {
      p.z() = r;
      v.z() = 0.0;
      s->phase = BallState::Phase::kRolling;
    }
  }
  s->position_m = p;
  s->velocity_mps = v;
}

BallState BallSimulator::state(TimeNs t) const {
  const double ts = std::clamp(to_seconds(t), 0.0, static_cast<double>(samples_.size() - 1) * dt_);
  const auto i = std::min(static_cast<std::size_t>(ts / dt_), samples_.size() - 2);
  const double s = ts / dt_ - static_cast<double>(i);
  const BallState& a = samples_[i];
  const BallState& b = samples_[i + 1];
  if (kick_after_[i] || a.phase != b.phase || a.bounces != b.bounces) return s < 0.5 ? a : b;
  // Cubic Hermite on position, linear on velocity.
  const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
  const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
  BallState out = a;
  out.position_m =
      h00 * a.position_m + h10 * dt_ * a.velocity_mps + h01 * b.position_m + h11 * dt_ * b.velocity_mps;
  out.velocity_mps = (1 - s) * a.velocity_mps + s * b.velocity_mps;
  return out;
}

}  // namespace msl::scene
