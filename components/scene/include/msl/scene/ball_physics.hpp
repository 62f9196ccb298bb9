// Ball flight, bounce and roll in the world frame: gravity, quadratic drag (RK4), restitution at the floor
// and rolling friction. Pre-integrated once; states at any time by Hermite interpolation.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "msl/common/time.hpp"
#include "msl/scene/scenario.hpp"

namespace msl::scene {

/// Ball centre state in world [m, m/s] and its phase.
struct BallState {
  enum class Phase { kRest, kFlight, kRolling };
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Phase phase = Phase::kRest;
  int bounces = 0;  ///< floor contacts since the last kick
};

/// Deterministic ball trajectory for one scenario, valid for t in [0, horizon]; outside it the end states
/// hold.
class BallSimulator {
 public:
  /// Integrates from time zero to horizon_s (at least the scenario duration).
  BallSimulator(const BallSpec& ball, const PhysicsSpec& physics, std::vector<Kick> kicks, double horizon_s);

  /// State at t ns after scenario time zero.
  BallState state(TimeNs t) const;
  /// Drag acceleration coefficient k [1/m]: a_drag = -k |v| v.
  double drag_k_per_m() const { return k_drag_; }
  double horizon_s() const { return horizon_s_; }

 private:
  void step(BallState* s, double dt) const;
  BallSpec ball_;
  PhysicsSpec physics_;
  double k_drag_ = 0.0;
  double horizon_s_ = 0.0;
  double dt_ = 0.0005;
  std::vector<BallState> samples_;  // samples_[i] at i * dt_
  std::vector<char> kick_after_;    // 1 if a kick happens between sample i and i+1 (no interpolation)
};

}  // namespace msl::scene
