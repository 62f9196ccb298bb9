// Ground-truth robot motion for the simulator: a differential-drive robot following commanded (v, omega)
// segments with acceleration limits, and its upper body (kicker) turning at commanded rates. DDS-free,
// deterministic. Frames: world (field centre, x towards the opponent goal, z up), base_link (wheelbase
// centre, x forward).
#pragma once

#include <vector>

#include "msl/common/time.hpp"
#include "msl/geometry/pose.hpp"

namespace msl::robot_sim {

/// One commanded segment; the robot ramps towards the command at the acceleration limits.
struct DriveSegment {
  double duration_s = 1.0;         ///< how long the command holds [s]
  double v_mps = 0.0;              ///< forward speed command [m/s]
  double omega_radps = 0.0;        ///< yaw rate command [rad/s]
  double kicker_rate_radps = 0.0;  ///< kicker joint rate command [rad/s] (no ramp)
};

/// Drive profile: initial pose, segments (the last one holds after its end), limits, wheel geometry.
struct DriveProfile {
  geometry::PlanarPose initial;        ///< pose at t = 0
  double initial_kicker_rad = 0.0;     ///< kicker joint angle at t = 0 [rad]
  std::vector<DriveSegment> segments;  ///< in order from t = 0
  double max_accel_mps2 = 1.5;         ///< |dv/dt| limit [m/s^2]
  double max_yaw_accel_radps2 = 3.0;   ///< |domega/dt| limit [rad/s^2]
  double wheel_radius_m = 0.05;        ///< true wheel radius [m]
  double wheel_separation_m = 0.40;    ///< true wheel separation [m]
  double step_s = 0.001;               ///< integration step [s]
};

/// True robot state at one time (time relative to the profile's t = 0).
struct RobotTruth {
  TimeNs t = 0;                  ///< time since the profile start [ns]
  geometry::PlanarPose pose;     ///< base_link in world
  double v_mps = 0.0;            ///< forward speed [m/s]
  double omega_radps = 0.0;      ///< yaw rate [rad/s]
  double accel_mps2 = 0.0;       ///< forward acceleration [m/s^2]
  double kicker_rad = 0.0;       ///< kicker joint angle relative to base_link [rad]
  double left_wheel_rad = 0.0;   ///< cumulative true left wheel angle (no slip) [rad]
  double right_wheel_rad = 0.0;  ///< cumulative true right wheel angle (no slip) [rad]
  double distance_m = 0.0;       ///< path length travelled [m]
};

/// Integrates a DriveProfile forward in time; queries must not go backwards (copy the object to branch).
class DriveSimulator {
 public:
  explicit DriveSimulator(const DriveProfile& profile);
  /// Truth at t >= the previous query [ns since profile start]; linear interpolation between integration
  /// steps.
  RobotTruth at(TimeNs t);
  const DriveProfile& profile() const { return profile_; }
  /// Total duration of the segments [s].
  double duration_s() const;

 private:
  void step();
  DriveSegment command_at(double t_s) const;
  DriveProfile profile_;
  RobotTruth prev_;
  RobotTruth cur_;
};

/// A 60 s test drive: straights, arcs, spins in place and stops, kicker turning back and forth.
DriveProfile example_drive_profile();

}  // namespace msl::robot_sim
