// Synthetic robot sensors from ground truth: wheel encoders (cumulative angles, quantised), the kicker joint,
// and an IMU (gyro + accelerometer with constant bias, bias random walk and white noise). Deterministic for a
// seed. Samples are stamped on the profile timeline (ns since t = 0); the node adds the deployment time zero.
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "msl/common/time.hpp"
#include "msl/robot_sim/drive.hpp"

namespace msl::robot_sim {

/// Extra wheel rotation without ground motion (spin / slip) on one wheel during [start_s, start_s +
/// duration_s).
struct SlipEvent {
  double start_s = 0.0;
  double duration_s = 0.0;
  bool left = true;               ///< true: left wheel, false: right wheel
  double extra_rate_radps = 0.0;  ///< added wheel angle rate [rad/s]
};

/// Sensor model parameters (defaults: EuRoC ADIS16448-like IMU, 4096-tick encoders).
struct SensorParams {
  double joint_rate_hz = 100.0;                    ///< /robot/joint_states rate [Hz]
  double imu_rate_hz = 200.0;                      ///< /robot/imu rate [Hz]
  std::uint32_t encoder_ticks_per_rev = 4096;      ///< 0 = continuous
  double wheel_angle_noise_rad = 0.0;              ///< white noise on reported wheel angles [rad]
  double kicker_noise_rad = 0.0;                   ///< white noise on the reported kicker angle [rad]
  Eigen::Vector3d gyro_bias_radps{0.0, 0.0, 0.0};  ///< constant gyro bias [rad/s]
  double gyro_noise_density = 1.7e-4;              ///< [rad/s/sqrt(Hz)]
  double gyro_bias_random_walk = 0.0;              ///< [rad/s^2/sqrt(Hz)]
  Eigen::Vector3d accel_bias_mps2{0.0, 0.0, 0.0};  ///< constant accelerometer bias [m/s^2]
  double accel_noise_density = 2.0e-3;             ///< [m/s^2/sqrt(Hz)]
  double gravity_mps2 = 9.81;                      ///< [m/s^2]
  std::vector<SlipEvent> slips;                    ///< injected wheel slip
  std::uint32_t seed = 1;                          ///< noise seed
};

/// One joint sample: cumulative wheel angles and the kicker angle.
struct JointReading {
  TimeNs t = 0;  ///< [ns since profile start]
  double left_wheel_rad = 0.0;
  double right_wheel_rad = 0.0;
  double kicker_rad = 0.0;
};

/// One IMU sample in base_link axes.
struct ImuReading {
  TimeNs t = 0;                                          ///< [ns since profile start]
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  ///< angular rate [rad/s]
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  ///< specific force [m/s^2] (+g on z at rest)
};

/// Everything due in one advance, in time order per stream.
struct SensorBatch {
  std::vector<JointReading> joints;
  std::vector<ImuReading> imu;
  std::vector<RobotTruth> truth;  ///< truth at each IMU sample time
};

/// Ground truth at a time [ns since time zero]; called with non-decreasing times.
using TruthFunction = std::function<RobotTruth(TimeNs)>;

/// Truth of a DriveSimulator (owns a copy of it).
TruthFunction drive_truth(const DriveProfile& profile);

/// Produces the sensor samples of a truth source (a DriveSimulator or the shared scene, see scene_truth.hpp).
/// Copyable when the truth function is (copy to branch a run).
class SensorSimulator {
 public:
  SensorSimulator(TruthFunction truth, const SensorParams& params);
  SensorSimulator(const DriveProfile& profile, const SensorParams& params)
      : SensorSimulator(drive_truth(profile), params) {}
  /// Appends every sample with t <= until (ns since profile start) not produced yet.
  void advance_to(TimeNs until, SensorBatch* batch);
  const SensorParams& params() const { return params_; }
  /// Current true gyro bias (with the random walk) [rad/s].
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }

 private:
  double slip_angle(bool left, double t_s) const;
  JointReading joint_reading(const RobotTruth& truth);
  ImuReading imu_reading(const RobotTruth& truth, double dt_s);

  TruthFunction truth_;
  SensorParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d gyro_bias_;
  std::int64_t next_joint_ = 0;  // sample indices
  std::int64_t next_imu_ = 0;
};

/// Reported encoder angle: floor to whole ticks (0 ticks = continuous).
double quantise(double angle_rad, std::uint32_t ticks_per_rev);

}  // namespace msl::robot_sim
