// Ball motion models: ballistic (paper eq. 7), ballistic with quadratic drag (RK4), rolling, and the floor
// bounce. State x = [p; v] of the ball centre in world [m, m/s]; the floor is z = 0, contact when p_z = ball
// radius.
#pragma once

#include <optional>

#include "msl/trajectory_estimator/params.hpp"
#include "msl/trajectory_estimator/types.hpp"

namespace msl::trajectory_estimator {

/// A motion model with its physics; copyable value type.
class MotionModel {
 public:
  explicit MotionModel(MotionModelType type = MotionModelType::kBallistic,
                       const PhysicsParams& physics = PhysicsParams{});

  MotionModelType type() const { return type_; }
  const PhysicsParams& physics() const { return physics_; }
  /// Drag constant k = 0.5 rho Cd A / m [1/m] (acceleration = -k |v| v).
  double drag_constant() const;

  /// Drag coefficient the 6-state propagation uses (physics().drag_coefficient).
  double drag_coefficient() const { return physics_.drag_coefficient; }
  /// The same model with another drag coefficient.
  MotionModel with_drag_coefficient(double cd) const;
  /// Is Cd a state of the flight estimators (drag model and physics().estimate_drag_coefficient)?
  bool estimates_drag() const;

  /// State after dt_s of the flight state x = [p; v; cd], the drag coefficient taken from x[6]; optional
  /// 6x7 Jacobian d(out)/dx (the cd column is zero for the ballistic model).
  Vector6d propagate_flight(const Vector7d& x, double dt_s, Eigen::Matrix<double, 6, 7>* jacobian) const;

  /// State after dt_s seconds (dt may be negative). No bounce handling: a flight segment.
  Vector6d propagate(const Vector6d& x, double dt_s) const;
  /// Same, with the 6x6 state transition Jacobian d(out)/dx (closed form for ballistic, autodiff otherwise).
  Vector6d propagate(const Vector6d& x, double dt_s, Matrix6d* jacobian) const;

  /// Time [s] from x until the ball centre descends to z = ball radius (floor contact), searched up to
  /// horizon_s; none if it does not happen (or for the rolling model).
  std::optional<double> time_to_floor(const Vector6d& x, double horizon_s) const;

  /// State just after a floor bounce of a state at contact: v_z -> -restitution v_z, horizontal velocity
  /// scaled by bounce_tangential_retention, p_z set to the ball radius.
  Vector6d bounce(const Vector6d& x_at_contact) const;

 private:
  MotionModelType type_;
  PhysicsParams physics_;
};

}  // namespace msl::trajectory_estimator
