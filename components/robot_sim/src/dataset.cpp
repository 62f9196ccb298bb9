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
    // Both are required: every camera pose comes from the wheels and the kicker joint (joints0) and the gyro
    // (imu0); without one the estimator would run on no pose at all and say nothing.
    if (d.joints.empty())
      throw DatasetError(folder + ": " + dataset::kJoints +
                         " missing or empty (wheels and kicker: the camera pose)");
    if (d.imu.empty())
      throw DatasetError(folder + ": " + dataset::kImu + " missing or empty (the gyro: the camera heading)");
    d.epoch = dataset::epoch(folder).value_or(0);
  } catch (const dataset::DatasetError& e) {
    throw DatasetError(e.what());
  }
  return d;
}

}  // namespace msl::robot_sim
