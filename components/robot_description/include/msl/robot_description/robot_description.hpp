// One robot's description: what the nav fuser, the estimator, msl-eval and msl-export need to know about the
// hardware. One YAML form (config/robots/default.yaml documents every key); a DATASET.md folder carries the
// same in its sensor files (cam0/joints0/imu0 sensor.yaml, robot.yaml). DDS-free, no scene code.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace msl::robot_description {

/// A description that cannot be used: what() names the file (and line and key where known).
class DescriptionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Wheels {
  double radius_m = 0.05;
  double separation_m = 0.40;
  std::uint32_t encoder_ticks_per_rev = 4096;  ///< 0 = continuous angles
};

struct Imu {
  double rate_hz = 200.0;
  double gyroscope_noise_density = 1.7e-4;      ///< [rad/s/sqrt(Hz)]
  double gyroscope_random_walk = 2.0e-5;        ///< [rad/s^2/sqrt(Hz)]
  double accelerometer_noise_density = 2.0e-3;  ///< [m/s^2/sqrt(Hz)]
  double accelerometer_random_walk = 3.0e-3;    ///< [m/s^3/sqrt(Hz)]
};

/// sensor_msgs/JointState names.
struct Joints {
  std::string left_wheel = "left_wheel";
  std::string right_wheel = "right_wheel";
  std::string kicker = "kicker";  ///< the upper body's yaw joint that carries the camera (paper eq. 1)
};

struct Camera {
  int width_px = 640;
  int height_px = 480;
  double rate_hz = 30.0;
  std::array<double, 4> intrinsics{554.0, 554.0, 320.0, 240.0};  ///< fx fy cx cy [px]
  std::array<double, 5> distortion{-0.05, 0.01, 0.0, 0.0, 0.0};  ///< k1 k2 p1 p2 k3 (plumb_bob)
  /// Optical frame -> kicker frame, row-major 4x4 (EuRoC T_BS): 0.2 m forward, 0.7 m up, pitched up 12 deg.
  std::array<double, 16> T_kicker_camera{
      0.0, 0.20791169081775934, 0.9781476007338057,  0.2, -1.0, 0.0, 0.0, 0.0,
      0.0, -0.9781476007338057, 0.20791169081775934, 0.7, 0.0,  0.0, 0.0, 1.0};
};

struct Ball {
  double radius_m = 0.11;
  double mass_kg = 0.43;
};

/// Where the robot starts (world frame), when a dataset or scenario says so.
struct StartPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
};

struct RobotDescription {
  std::string name = "default";
  Wheels wheels;
  Imu imu;
  Joints joints;
  Camera camera;
  Ball ball;
  std::optional<StartPose> start;  ///< where it starts: YAML `start` (a scenario's), a dataset's robot.yaml
};

/// A robot YAML file (every key optional; unknown keys and out-of-range values are errors with file:line), or
/// a DATASET.md folder (its sensor files; cam0/sensor.yaml required). Throws DescriptionError.
RobotDescription load_robot_description(const std::string& path);
/// The robot YAML form of `robot` (every key), loadable by load_robot_description.
std::string to_yaml(const RobotDescription& robot);

/// What a DATASET.md folder's sensor files say, as written (absent keys and files: none): cam0/sensor.yaml
/// (required, with intrinsics), joints0/ and imu0/sensor.yaml, robot.yaml. The one parser of those files.
struct DatasetSensors {
  Camera camera;                                       ///< T_kicker_camera: the default unless has_mount
  bool has_mount = false;                              ///< cam0 T_BS given
  std::optional<double> wheel_radius_m;                ///< joints0 wheel_radius
  std::optional<double> wheel_separation_m;            ///< joints0 wheel_separation
  std::optional<std::uint32_t> encoder_ticks_per_rev;  ///< joints0 (0 = continuous)
  std::optional<double> imu_rate_hz;
  std::optional<double> gyroscope_noise_density;  ///< imu0 (a 0 is "not given")
  std::optional<double> gyroscope_random_walk;
  std::optional<double> accelerometer_noise_density;
  std::optional<double> accelerometer_random_walk;
  std::optional<StartPose> start;       ///< robot.yaml x, y, theta
  std::optional<std::string> scenario;  ///< robot.yaml `scenario` (the simulator's name for it)
};
/// Throws DescriptionError naming the file (and line).
DatasetSensors read_dataset_sensors(const std::string& root);
/// A camera sensor file (cam0/sensor.yaml: intrinsics required; resolution, rate, distortion, T_BS optional).
Camera read_camera_sensor_yaml(const std::string& path, bool* has_mount = nullptr);
/// The robot of a DATASET.md folder: its sensor files over the default robot. Throws DescriptionError.
RobotDescription read_dataset_description(const std::string& root);
/// What a writer knows beyond the description: where values came from, and what it does not know.
struct DatasetFileNotes {
  std::string comment;  ///< `comment:` of each sensor file ("" = none)
  /// Lines written as '# ...' at the top of each file (e.g. where a value came from).
  std::vector<std::string> cam0, imu0, joints0, robot;
  bool accelerometer_noise_known = true;        ///< false: accelerometer_noise_density left out
  bool accelerometer_random_walk_known = true;  ///< false: accelerometer_random_walk left out
  std::array<double, 16> T_base_imu{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};  ///< imu0 T_BS
  std::optional<double> joints_rate_hz;        ///< joints0 rate_hz
};
/// Writes cam0/, joints0/, imu0/sensor.yaml and, with a start pose, robot.yaml (the scene export and msl-export
/// both write through here). Distortion: 4 coefficients when k3 is 0 (EuRoC radial-tangential), else 5.
void write_dataset_description(const RobotDescription& robot, const std::string& root,
                               const DatasetFileNotes& notes = {});

}  // namespace msl::robot_description
