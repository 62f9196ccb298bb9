// Robot sensor playback from a dataset folder (DATASET.md, ASL/EuRoC layout + joints0): joints0/data.csv and
// imu0/data.csv. CSV: one '#' header line, comma separated, extra columns ignored, "\r\n" accepted.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "msl/robot_sim/sensors.hpp"

namespace msl::robot_sim {

/// A malformed dataset file: what() is "<file>:<line>: <reason>".
class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Rows of a numeric CSV with at least min_columns columns (extra ignored), in file order.
std::vector<std::vector<double>> read_numeric_csv(const std::string& path, std::size_t min_columns);

/// joints0/data.csv: timestamp [ns], left_wheel, right_wheel, kicker [rad]; t = timestamp as written.
std::vector<JointReading> load_joints_csv(const std::string& path);
/// imu0/data.csv: timestamp [ns], gyro x y z [rad/s], accel x y z [m/s^2].
std::vector<ImuReading> load_imu_csv(const std::string& path);
/// First timestamp of a CSV whose first column is ns (cam0/data.csv too), none if it has no rows or is
/// missing.
std::optional<TimeNs> first_timestamp(const std::string& path);

/// A dataset's robot streams, time ordered.
struct RobotDataset {
  std::vector<JointReading> joints;
  std::vector<ImuReading> imu;
  TimeNs epoch =
      0;  ///< dataset time that maps to the deployment's time zero: first cam0 stamp, else first sample
};

/// Loads joints0 and imu0 of a dataset folder (either may be missing, not both); throws DatasetError.
RobotDataset load_robot_dataset(const std::string& folder);

}  // namespace msl::robot_sim
