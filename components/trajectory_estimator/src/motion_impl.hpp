// Templated motion models (paper eq. 7 and the drag / rolling extensions), usable with double and ceres::Jet.
// Private to the library: keeps templates out of the public headers.
#pragma once

#include <algorithm>
#include <cmath>

#include "msl/trajectory_estimator/params.hpp"

namespace msl::trajectory_estimator::detail {

/// Constants a propagation needs, precomputed once.
struct MotionConstants {
  MotionModelType type = MotionModelType::kBallistic;
  double g = 9.81;             // [m/s^2]
  double k_drag = 0.0;         // 0.5 rho Cd A / m [1/m]
  double k_per_cd = 0.0;       // 0.5 rho A / m [1/m]: k_drag = k_per_cd * Cd
  double rolling_decel = 0.6;  // [m/s^2]
  double rk4_max_step = 0.02;  // [s]

  static MotionConstants from(MotionModelType type, const PhysicsParams& p) {
    MotionConstants c;
    c.type = type;
    c.g = p.gravity_mps2;
    const double area = M_PI * p.ball_radius_m * p.ball_radius_m;
    c.k_per_cd = 0.5 * p.air_density_kgpm3 * area / p.ball_mass_kg;
    c.k_drag = c.k_per_cd * p.drag_coefficient;
    c.rolling_decel = p.rolling_deceleration_mps2;
    c.rk4_max_step = p.rk4_max_step_s > 1e-4 ? p.rk4_max_step_s : 1e-4;
    return c;
  }
};

// Paper eq. 7.
template <typename T>
void propagate_ballistic(const T* x, double dt, double g, T* out) {
  out[0] = x[0] + x[3] * dt;
  out[1] = x[1] + x[4] * dt;
  out[2] = x[2] + x[5] * dt - 0.5 * g * dt * dt;
  out[3] = x[3];
  out[4] = x[4];
  out[5] = x[5] - g * dt;
}

// dv/dt = -g e_z - k |v| v. K is double, or T when the drag constant is estimated with the state.
template <typename T, typename K>
void drag_derivative(const T* s, double g, const K& k, T* ds) {
  using std::sqrt;
  const T speed = sqrt(s[3] * s[3] + s[4] * s[4] + s[5] * s[5] + 1e-12);
  ds[0] = s[3];
  ds[1] = s[4];
  ds[2] = s[5];
  ds[3] = -k * speed * s[3];
  ds[4] = -k * speed * s[4];
  ds[5] = -g - k * speed * s[5];
}

// Classic RK4 with n = ceil(|dt| / max_step) equal steps (dt may be negative).
template <typename T, typename K>
void propagate_drag(const T* x, double dt, const MotionConstants& c, const K& k, T* out) {
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(dt) / c.rk4_max_step)));
  const double h = dt / n;
  T s[6], k1[6], k2[6], k3[6], k4[6], tmp[6];
  for (int i = 0; i < 6; ++i) s[i] = x[i];
  for (int step = 0; step < n; ++step) {
    drag_derivative(s, c.g, k, k1);
    for (int i = 0; i < 6; ++i) tmp[i] = s[i] + 0.5 * h * k1[i];
    drag_derivative(tmp, c.g, k, k2);
    for (int i = 0; i < 6; ++i) tmp[i] = s[i] + 0.5 * h * k2[i];
    drag_derivative(tmp, c.g, k, k3);
    for (int i = 0; i < 6; ++i) tmp[i] = s[i] + h * k3[i];
    drag_derivative(tmp, c.g, k, k4);
    for (int i = 0; i < 6; ++i) s[i] = s[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  for (int i = 0; i < 6; ++i) out[i] = s[i];
}

// Rolling on the floor: constant deceleration a opposite to the horizontal velocity until it stops; height
// and vertical velocity follow a constant-velocity model (the fit keeps them near radius / zero).
template <typename T>
void propagate_rolling(const T* x, double dt, double a, T* out) {
  using std::sqrt;
  const T speed = sqrt(x[3] * x[3] + x[4] * x[4] + 1e-12);
  T te = T(dt);
  if (dt > 0.0 && a > 0.0) {
    const T t_stop = speed / a;
    if (t_stop < te) te = t_stop;
  }
  const T ux = x[3] / speed;
  const T uy = x[4] / speed;
  out[0] = x[0] + x[3] * te - 0.5 * a * te * te * ux;
  out[1] = x[1] + x[4] * te - 0.5 * a * te * te * uy;
  out[2] = x[2] + x[5] * dt;
  const T scale = 1.0 - a * te / speed;
  out[3] = x[3] * scale;
  out[4] = x[4] * scale;
  out[5] = x[5];
}

// cd: the drag coefficient, a double or a T estimated with the state (only the drag model uses it).
template <typename T, typename K>
void propagate_cd(const T* x, double dt, const MotionConstants& c, const K& cd, T* out) {
  switch (c.type) {
    case MotionModelType::kDrag:
      propagate_drag(x, dt, c, cd * c.k_per_cd, out);
      return;
    case MotionModelType::kRolling:
      propagate_rolling(x, dt, c.rolling_decel, out);
      return;
    case MotionModelType::kBallistic:
    default:
      propagate_ballistic(x, dt, c.g, out);
      return;
  }
}

template <typename T>
void propagate(const T* x, double dt, const MotionConstants& c, T* out) {
  if (c.type == MotionModelType::kDrag) {
    propagate_drag(x, dt, c, c.k_drag, out);
    return;
  }
  propagate_cd(x, dt, c, 0.0, out);
}

}  // namespace msl::trajectory_estimator::detail
