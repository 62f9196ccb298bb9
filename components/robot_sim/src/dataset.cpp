#include "msl/robot_sim/dataset.hpp"

#include "msl/dataset/dataset.hpp"

namespace msl::robot_sim {

RobotDataset load_robot_dataset(const std::string& folder) {
  RobotDataset d;
  try {
    for (const auto& r : dataset::read_joints(folder))
      d.joints.push_back(JointReading{r.stamp, r.left_wheel_rad, r.right_wheel_rad, r.kicker_rad});
    for (const auto& r : dataset::read_imu(folder)) {
      ImuReading i;
      i.t = r.stamp;
      i.gyro_radps = r.gyro_radps;
      i.accel_mps2 = r.accel_mps2;
      d.imu.push_back(i);
    }
    if (d.joints.empty() && d.imu.empty())
      throw DatasetError(folder + ": neither " + dataset::kJoints + " nor " + dataset::kImu);
    d.epoch = dataset::epoch(folder).value_or(0);
  } catch (const dataset::DatasetError& e) {
    throw DatasetError(e.what());
  }
  return d;
}

}  // namespace msl::robot_sim
