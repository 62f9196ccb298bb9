// msl-export's work: turns a recording into the files of DATASET.md: the track CSV from BallTrackArray
// topics, and a complete dataset folder: cam0 PNGs + data.csv from images, imu0/data.csv from Imu,
// joints0/data.csv from JointState, the sensor.yaml files and robot.yaml from the recorded CameraInfo, /tf
// (or /odom) and the sample stamps, plus what no topic carries (wheel geometry, encoder resolution, gyro
// noise) from a nav fuser configuration; ball0/robot0 ground truth when the simulator's topics were
// recorded. The folder is written under DIR.partial and renamed to DIR only when it is complete. Decodes with
// the generated types' CDR code; creates no DDS entity.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "msl/recorder/mcap_reader.hpp"

namespace msl::recorder {

/// What a dataset needs and no recorded topic carries, and the frame names of /tf.
struct SensorConfig {
  double wheel_radius_m = 0.05;             ///< joints0 wheel_radius [m]
  double wheel_separation_m = 0.40;         ///< joints0 wheel_separation [m]
  std::uint32_t encoder_ticks_per_rev = 0;  ///< joints0 encoder_ticks_per_rev (0 = continuous)
  double gyro_noise_density = 1.7e-4;       ///< imu0 gyroscope_noise_density [rad/s/sqrt(Hz)]
  double gyro_random_walk = 2.0e-5;         ///< imu0 gyroscope_random_walk [rad/s^2/sqrt(Hz)]
  std::string world = "world", base = "base_link", kicker = "kicker", camera = "camera";  ///< /tf frames
  std::string source = "built-in defaults";  ///< where these values came from (written into the YAML files)
};

/// The nav fuser's own loader on `path` (every key optional, defaults as msl_nav_fuser's); its `robot`, or
/// `robot` when given (a robot description or dataset folder, as msl_nav_fuser's --set robot=), is applied as
/// msl_nav_fuser applies it. Throws std::runtime_error naming file and key.
SensorConfig load_sensor_config(const std::string& nav_config_path, const std::string& robot = "");

struct ExportOptions {
  std::vector<std::pair<std::string, std::string>> csv;  ///< (topic, CSV path); topic of BallTrackArray
  std::string dataset_dir;                               ///< "" = no dataset folder
  std::string image_topic = "/camera/image_raw";
  std::string imu_topic = "/robot/imu";
  std::string joints_topic = "/robot/joint_states";
  std::vector<std::string> joint_names = {"left_wheel", "right_wheel", "kicker"};  ///< joints0 columns
  std::string camera_info_topic = "/camera/camera_info";
  std::string tf_topic = "/tf";
  std::string tf_static_topic = "/tf_static";
  std::string odom_topic = "/odom";
  std::string ball_truth_topic = "/sim/ball_truth";    ///< -> ball0/data.csv when recorded
  std::string robot_truth_topic = "/sim/robot_truth";  ///< -> robot0/data.csv when recorded
  /// Only the data files (no sensor.yaml, no robot.yaml): for recordings without camera_info or /tf. The
  /// folder is then not a complete dataset.
  bool data_only = false;
  SensorConfig sensors;
  std::string source_name;  ///< the recording's name, written into the YAML comments
};

struct ExportResult {
  std::map<std::string, std::uint64_t>
      rows;                             ///< output name ("tracks.csv", "cam0", "imu0", "joints0") -> rows
  std::uint64_t undecodable = 0;        ///< messages whose CDR did not decode
  std::uint64_t skipped = 0;            ///< images of unsupported encodings, joint states lacking a joint
  std::string damage;                   ///< reader error when the file is damaged
  std::vector<std::string> provenance;  ///< "cam0/sensor.yaml intrinsics: first CameraInfo on ..." lines
};

/// Streams the whole file once; throws std::runtime_error when an output cannot be written, when DIR exists
/// and is not empty, or (unless data_only) when the recording lacks what a complete dataset needs (the
/// message names every missing item; nothing is left at DIR then).
ExportResult export_recording(McapReader& reader, const ExportOptions& options);

/// `base` with every topic under namespace `ns` (/robot1): a robot's topics in a team recording.
ExportOptions robot_options(const ExportOptions& base, const std::string& ns);

/// One robot of a team recording: its namespace and what no topic carries of it.
struct TeamExportRobot {
  std::string ns;  ///< /robot1: its folder is robot1
  SensorConfig sensors;
};
/// A team dataset (DATASET.md "Team datasets") from a recording of several robots: team.yaml, one dataset
/// folder per robot (export_recording with robot_options) and the ball truth once at the top (the first
/// robot's /sim/ball_truth). Written under DIR.partial, renamed at the end. Throws std::runtime_error naming
/// the robot when its folder cannot be made. Results in robot order.
std::vector<ExportResult> export_team_recording(McapReader& reader, const ExportOptions& base,
                                                const std::vector<TeamExportRobot>& robots);

}  // namespace msl::recorder
