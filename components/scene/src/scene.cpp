#include "msl/scene/scene.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace msl::scene {

namespace {
// Horizon of the pre-integrated trajectories: the scenario plus a margin for late queries.
double horizon(const Scenario& s) { return s.duration_s + 2.0; }
}  // namespace

std::optional<SphereProjection> project_sphere(const geometry::PinholeCamera& camera,
                                               const Eigen::Vector3d& c, double radius_m) {
  const double d = c.norm();
  if (!(d > radius_m * 1.0001)) return std::nullopt;
  const Eigen::Vector3d axis = c / d;
  Eigen::Vector3d e1 = axis.unitOrthogonal();
  Eigen::Vector3d e2 = axis.cross(e1);
  // Tangent points of the cone from the camera centre: a circle around the axis.
  const double along = d - radius_m * radius_m / d;
  const double across = radius_m * std::sqrt(d * d - radius_m * radius_m) / d;
  constexpr int kPoints = 48;
  Eigen::Matrix<double, kPoints, 3> a;
  Eigen::Matrix<double, kPoints, 1> b;
  for (int i = 0; i < kPoints; ++i) {
    const double phi = 2.0 * M_PI * i / kPoints;
    const Eigen::Vector3d x = axis * along + across * (std::cos(phi) * e1 + std::sin(phi) * e2);
    const auto px = camera.project(x, 1e-3);
    if (!px) return std::nullopt;
    // Kasa circle fit: u^2 + v^2 = 2 a u + 2 b v + c.
    a(i, 0) = 2.0 * px->x();
    a(i, 1) = 2.0 * px->y();
    a(i, 2) = 1.0;
    b(i) = px->squaredNorm();
  }
  const Eigen::Vector3d sol = a.colPivHouseholderQr().solve(b);
  const auto centre = camera.project(c, 1e-3);
  if (!centre) return std::nullopt;
  SphereProjection p;
  p.centre_px = *centre;
  p.outline_centre_px = sol.head<2>();
  p.outline_radius_px = std::sqrt(std::max(0.0, sol(2) + sol.head<2>().squaredNorm()));
  p.depth_m = c.z();
  p.distance_m = d;
  return p;
}

SceneSimulator::SceneSimulator(Scenario scenario)
    : scenario_(std::move(scenario)),
      robot_(scenario_.robot, horizon(scenario_), scenario_.physics.gravity_mps2),
      camera_(scenario_.camera.intrinsics, scenario_.camera.distortion),
      kicker_camera_(scenario_.kicker_camera_pose()) {
  balls_.emplace_back(scenario_.ball, scenario_.physics, scenario_.kicks, horizon(scenario_));
  for (const OtherBall& b : scenario_.other_balls)
    balls_.emplace_back(b.ball, scenario_.physics, b.kicks, horizon(scenario_));
}

const BallSpec& SceneSimulator::ball_spec(int index) const {
  return index == 0 ? scenario_.ball : scenario_.other_balls.at(static_cast<std::size_t>(index - 1)).ball;
}

const std::vector<Kick>& SceneSimulator::ball_kicks(int index) const {
  return index == 0 ? scenario_.kicks : scenario_.other_balls.at(static_cast<std::size_t>(index - 1)).kicks;
}

geometry::Pose3 SceneSimulator::camera_pose(TimeNs t) const {
  const RobotTruth r = robot_.truth(t);
  return geometry::camera_pose_in_world(r.pose, r.kicker_rad, kicker_camera_);
}

TimeNs SceneSimulator::frame_time(int k) const {
  return static_cast<TimeNs>(std::llround(static_cast<double>(k) * 1e9 / scenario_.camera.rate_hz));
}

namespace {
// Uniform in [0, 1) from the seed, a stream tag and the frame index (splitmix64).
double frame_uniform(std::uint64_t seed, std::uint64_t tag, int k) {
  std::uint64_t z =
      seed * 0x9E3779B97F4A7C15ull + tag * 0xBF58476D1CE4E5B9ull + static_cast<std::uint64_t>(k);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
}
}  // namespace

TimeNs SceneSimulator::recorded_stamp(int k) const {
  const double j = scenario_.camera.stamp_jitter_s;
  if (!(j > 0.0)) return frame_time(k);
  const double off = (2.0 * frame_uniform(scenario_.seed, 1, k) - 1.0) * j;
  return frame_time(k) + static_cast<TimeNs>(std::llround(off * 1e9));
}

bool SceneSimulator::frame_dropped(int k) const {
  const double p = scenario_.camera.drop_fraction;
  return p > 0.0 && frame_uniform(scenario_.seed, 2, k) < p;
}

}  // namespace msl::scene
