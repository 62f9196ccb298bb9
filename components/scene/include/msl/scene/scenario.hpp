// Synthetic scenario description (config/scenarios/*.yaml): field, ball, kicks, physics, robot motion,
// camera, IMU and distractors. Plain data with in-code defaults; load_scenario() fills it from YAML and
// validates it. Frames: world = field centre, x towards the opponent goal, z up (our goal at x = -length/2).
// Times are seconds relative to scenario time zero unless a field says otherwise.
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "msl/geometry/camera_model.hpp"
#include "msl/geometry/pose.hpp"

namespace msl::scene {

/// A bad scenario file: what() is "<file>:<line>: key '<key>': <reason>".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// 8-bit colour in OpenCV channel order (blue, green, red).
using ColorBgr = std::array<double, 3>;

/// MSL field with lines, goals and the audience stands beyond the run-off area.
struct FieldSpec {
  double length_m = 22.0;       ///< touch line length along world x
  double width_m = 14.0;        ///< goal line length along world y
  double line_width_m = 0.125;  ///< white line width
  double runoff_m = 1.5;        ///< green area beyond the boundary lines
  double centre_circle_radius_m = 2.0;
  double penalty_depth_m = 2.25;  ///< penalty area depth from the goal line
  double penalty_width_m = 6.5;
  double goal_area_depth_m = 0.75;
  double goal_area_width_m = 3.5;
  double goal_width_m = 2.0;  ///< inner distance between the posts
  double goal_height_m = 1.0;
  double goal_depth_m = 0.6;
  double post_thickness_m = 0.12;
  double audience_distance_m = 3.0;  ///< audience wall distance beyond the boundary lines
  double audience_height_m = 3.5;    ///< audience wall height
  double audience_block_m = 0.35;    ///< size of the coloured blocks (people) on the audience wall
  double audience_ball_colour_fraction =
      0.0;  ///< share of the people wearing ball-coloured (orange/red) shirts
  ColorBgr grass_bgr{40, 135, 45};
  ColorBgr line_bgr{235, 235, 235};
  ColorBgr surround_bgr{90, 90, 90};  ///< floor beyond the run-off area
  ColorBgr ceiling_bgr{200, 190, 180};
};

/// The ball: a sphere of one colour, shaded by a light from above.
struct BallSpec {
  double radius_m = 0.11;
  ColorBgr color_bgr{0, 110, 255};                     ///< orange
  Eigen::Vector3d initial_position_m{0.0, 0.0, 0.11};  ///< rest position before the first kick
};

/// A kick: at time_s the ball is placed at position_m with velocity_mps (world frame).
struct Kick {
  double time_s = 0.0;
  Eigen::Vector3d position_m{0.0, 0.0, 0.11};
  Eigen::Vector3d velocity_mps{0.0, 0.0, 0.0};
};

/// Ball physics: gravity, quadratic drag, bounce and rolling friction.
struct PhysicsSpec {
  double gravity_mps2 = 9.81;
  double drag_coefficient = 0.25;  ///< Cd; drag acceleration = 0.5 rho Cd A |v| v / m
  double air_density_kgpm3 = 1.2;
  double ball_mass_kg = 0.43;
  double restitution = 0.65;          ///< vertical speed kept at a bounce
  double bounce_friction = 0.85;      ///< horizontal speed kept at a bounce
  double rolling_friction = 0.06;     ///< rolling deceleration / g
  double min_bounce_speed_mps = 0.4;  ///< below this vertical speed the ball rolls
  double step_s = 0.0005;             ///< integration step (RK4)
};

/// One differential-drive segment: constant commanded forward speed and yaw rate for duration_s; commands
/// change linearly over RobotMotionSpec::ramp_s at the start of each segment.
struct DriveSegment {
  double duration_s = 1.0;
  double v_mps = 0.0;        ///< forward speed of base_link
  double omega_radps = 0.0;  ///< yaw rate
};

/// Upper-body (kicker) angle relative to base_link at a time; between keyframes the angle follows a
/// smoothstep.
struct KickerKeyframe {
  double time_s = 0.0;
  double angle_rad = 0.0;
};

/// Robot: initial pose, wheel geometry, drive path and kicker motion.
struct RobotMotionSpec {
  geometry::PlanarPose initial_pose{-9.5, 0.0, 0.0};
  double wheel_radius_m = 0.05;
  double wheel_separation_m = 0.4;
  double ramp_s = 0.2;
  std::vector<DriveSegment> path;      ///< empty = standing still; after the last segment the robot stops
  std::vector<KickerKeyframe> kicker;  ///< empty = angle 0
};

/// Camera: model, pose in the kicker frame, timing, exposure and noise.
struct CameraSpec {
  geometry::CameraIntrinsics intrinsics{};
  geometry::RadTanDistortion distortion{};
  // Default mount: the default robot's (config/robots/default.yaml), 0.2 m forward, 0.7 m up, 12 deg up.
  Eigen::Vector3d position_in_kicker_m{0.2, 0.0, 0.7};
  double yaw_rad = 0.0;                    ///< optical axis yaw in the kicker frame
  double pitch_rad = 0.20943951023931953;  ///< optical axis pitch up
  /// The mount of the scenario's robot description (wins over position, yaw and pitch).
  std::optional<geometry::Pose3> mount;
  double rate_hz = 30.0;
  double exposure_s = 0.004;  ///< shutter time; the stamp is the exposure mid-point
  int blur_samples = 16;      ///< sub-samples per pixel (space and time) for the ball and moving objects
  double noise_sigma = 2.0;   ///< Gaussian pixel noise [8-bit levels]
  double stamp_jitter_s =
      0.0;  ///< recorded stamps = exposure mid-point + uniform(-j, j) (a driver's timing) [s]
  double drop_fraction = 0.0;  ///< share of frames the camera drops (never delivered) [0..1]
};

/// IMU in base_link (identity mounting) for the dataset export and robot_sim.
struct ImuSpec {
  double rate_hz = 200.0;
  double gyroscope_noise_density = 1.7e-4;      ///< [rad s^-1 Hz^-1/2]
  double gyroscope_random_walk = 2.0e-5;        ///< [rad s^-2 Hz^-1/2]
  double accelerometer_noise_density = 2.0e-3;  ///< [m s^-2 Hz^-1/2]
  double accelerometer_random_walk = 3.0e-3;    ///< [m s^-3 Hz^-1/2]
};

/// An object that is not the ball: a sphere (ball-like) or an axis-aligned box, optionally oscillating:
/// centre(t) = position_m + amplitude_m * sin(2 pi frequency_hz t + phase_rad).
struct Distractor {
  enum class Shape { kSphere, kBox };
  std::string name;
  Shape shape = Shape::kSphere;
  Eigen::Vector3d position_m{0.0, 0.0, 0.0};  ///< centre
  double radius_m = 0.11;                     ///< sphere
  Eigen::Vector3d size_m{0.3, 0.3, 0.3};      ///< box edge lengths
  ColorBgr color_bgr{0, 110, 255};
  Eigen::Vector3d amplitude_m{0.0, 0.0, 0.0};
  double frequency_hz = 0.0;
  double phase_rad = 0.0;
  /// Centre at time t_s.
  Eigen::Vector3d centre_at(double t_s) const;
  bool moving() const { return frequency_hz > 0.0 && amplitude_m.squaredNorm() > 0.0; }
};

/// A further ball in the scene (two balls in flight at once): the first ball's radius and physics, its own
/// colour, rest position and kicks.
struct OtherBall {
  BallSpec ball;
  std::vector<Kick> kicks;  ///< sorted by time
};

/// A whole scenario.
struct Scenario {
  std::string name = "unnamed";
  std::uint64_t seed = 1;  ///< seeds pixel noise, IMU noise and the audience pattern
  double duration_s = 3.0;
  FieldSpec field;
  BallSpec ball;
  std::vector<Kick> kicks;             ///< sorted by time
  std::vector<OtherBall> other_balls;  ///< balls 1, 2, ... (`ball` and `kicks` are ball 0)
  PhysicsSpec physics;
  RobotMotionSpec robot;
  CameraSpec camera;
  ImuSpec imu;
  std::vector<Distractor> distractors;

  /// T_kicker_camera from the camera spec.
  geometry::Pose3 kicker_camera_pose() const;
  /// Number of camera frames in duration_s.
  int frame_count() const;
};

/// Loads and validates a scenario file. Unknown keys are errors. `robot_description: FILE` (relative to the
/// scenario) names the simulated robot (config/robots form): its wheels, IMU, camera intrinsics + mount and
/// ball replace the defaults, and the scenario may not repeat those keys; the scenario keeps what is its own
/// (where the robot starts and drives, kicks, field, rendering and camera timing). Angles in YAML are in
/// degrees where the key ends in _deg; kicks may give velocity_mps: [vx, vy, vz] or speed_mps + elevation_deg
/// + azimuth_deg (azimuth about world z from +x). `extends: FILE` (relative to the scenario) starts from
/// another scenario file: its maps are merged key by key, anything else (a list, a value) is replaced; a
/// second robot's view of the same flights is the file it extends with its own `name`, `seed` and `robot`.
Scenario load_scenario(const std::string& path);
/// Same, from YAML text; `source` names it in errors.
Scenario load_scenario_string(const std::string& yaml, const std::string& source);

}  // namespace msl::scene
