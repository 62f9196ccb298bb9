// Robot sensor playback from a dataset folder (DATASET.md): joints0 and imu0 as robot_sim's readings. The
// files are read by msl/dataset (one reader for every user of the folder).
#pragma once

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

/// A dataset's robot streams, time ordered.
struct RobotDataset {
  std::vector<JointReading> joints;
  std::vector<ImuReading> imu;
  TimeNs epoch =
      0;  ///< dataset time that maps to the deployment's time zero: first cam0 stamp, else first sample
};

/// Loads joints0 and imu0 of a dataset folder; throws DatasetError naming the folder and the file when either
/// is missing, empty or malformed.
RobotDataset load_robot_dataset(const std::string& folder);

}  // namespace msl::robot_sim
