// One DATASET.md folder (../shared/design/DATASET.md): the streams of one robot, read and written here only.
// CSVs: one '#' header line, comma separated, extra columns ignored, "\r\n" accepted; errors name file:line.
// The sensor files (cam0/joints0/imu0 sensor.yaml, robot.yaml) are the robot description
// (msl/robot_description: read_dataset_description / write_dataset_description).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "msl/common/time.hpp"

namespace msl::dataset {

/// A malformed or missing dataset file: what() is "<file>:<line>: <reason>" where a line is known.
class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The data files and their header lines.
inline constexpr const char* kImages = "cam0/data.csv";
inline constexpr const char* kImageFolder = "cam0/data";
inline constexpr const char* kJoints = "joints0/data.csv";
inline constexpr const char* kImu = "imu0/data.csv";
inline constexpr const char* kBallTruth = "ball0/data.csv";
inline constexpr const char* kRobotTruth = "robot0/data.csv";
inline constexpr const char* kImagesHeader = "#timestamp [ns],filename";
inline constexpr const char* kImuHeader =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
    "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]";
inline constexpr const char* kBallTruthHeader =
    "#timestamp [ns],p_x [m],p_y [m],p_z [m],v_x [m s^-1],v_y [m s^-1],v_z [m s^-1]";
inline constexpr const char* kRobotTruthHeader = "#timestamp [ns],x [m],y [m],theta [rad]";
/// joints0's header for these joint names ("#timestamp [ns],left_wheel [rad],...").
std::string joints_header(const std::vector<std::string>& names = {"left_wheel", "right_wheel", "kicker"});

struct ImageEntry {
  TimeNs stamp = 0;
  std::string file;  ///< name in cam0/data
};
struct JointRow {
  TimeNs stamp = 0;
  double left_wheel_rad = 0.0, right_wheel_rad = 0.0, kicker_rad = 0.0;
};
struct ImuRow {
  TimeNs stamp = 0;
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
};
struct BallRow {
  TimeNs stamp = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
};
struct RobotRow {
  TimeNs stamp = 0;
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;
};

/// Rows of a numeric CSV with at least min_columns columns (extra ignored), in file order; the first column
/// (a ns stamp) exactly, in `stamps`.
std::vector<std::vector<double>> read_numeric_csv(const std::string& path, std::size_t min_columns,
                                                  std::vector<TimeNs>* stamps = nullptr);

/// cam0/data.csv of `root` (or `root` itself being cam0): stamps and file names, in file order; throws when
/// it is missing or lists nothing.
std::vector<ImageEntry> read_images(const std::string& root);
/// The images' folder of `root` (root/cam0/data, or root/data when root is cam0).
std::string image_folder(const std::string& root);
/// joints0 / imu0 samples, strictly increasing stamps; empty when the file does not exist.
std::vector<JointRow> read_joints(const std::string& root);
std::vector<ImuRow> read_imu(const std::string& root);
/// ball<index>/data.csv: the ground truth of ball `index` (ball0 the first; more balls in flight at once
/// are ball1, ball2, ...).
std::string ball_truth_file(int index);
/// Number of balls with ground truth: ball0, ball1, ... up to the first missing one.
int ball_truth_count(const std::string& root);
/// Ground truth, increasing stamps (repeated stamps dropped); empty when the file does not exist.
std::vector<BallRow> read_ball_truth(const std::string& root, int ball = 0);
std::vector<RobotRow> read_robot_truth(const std::string& root);
/// Dataset time that a replay puts at its time zero: the first image, else the first joint or IMU sample.
std::optional<TimeNs> epoch(const std::string& root);

/// The data CSV lines (no newline), as the readers read them back.
std::string image_line(const ImageEntry& e);
std::string joint_line(const JointRow& r);
std::string imu_line(const ImuRow& r);
std::string ball_line(const BallRow& r);
std::string robot_line(const RobotRow& r);

}  // namespace msl::dataset
