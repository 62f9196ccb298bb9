#include "msl/robot_sim/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace msl::robot_sim {

double quantise(double angle_rad, std::uint32_t ticks_per_rev) {
  if (ticks_per_rev == 0) return angle_rad;
  const double q = 2.0 * M_PI / static_cast<double>(ticks_per_rev);
  return std::floor(angle_rad / q) * q;
}

TruthFunction drive_truth(const DriveProfile& profile) {
  return [drive = DriveSimulator(profile)](TimeNs t) mutable { return drive.at(t); };
}

SensorSimulator::SensorSimulator(TruthFunction truth, const SensorParams& params)
    : truth_(std::move(truth)), params_(params), rng_(params.seed), gyro_bias_(params.gyro_bias_radps) {}

double SensorSimulator::slip_angle(bool left, double t_s) const {
  double extra = 0.0;
  for (const SlipEvent& s : params_.slips) {
    if (s.left != left || t_s <= s.start_s) continue;
    extra += s.extra_rate_radps * std::min(t_s - s.start_s, s.duration_s);
  }
  return extra;
}

JointReading SensorSimulator::joint_reading(const RobotTruth& truth) {
  const double t_s = to_seconds(truth.t);
  JointReading j;
  j.t = truth.t;
  j.left_wheel_rad =
      quantise(truth.left_wheel_rad + slip_angle(true, t_s) + params_.wheel_angle_noise_rad * normal_(rng_),
               params_.encoder_ticks_per_rev);
  j.right_wheel_rad =
      quantise(truth.right_wheel_rad + slip_angle(false, t_s) + params_.wheel_angle_noise_rad * normal_(rng_),
               params_.encoder_ticks_per_rev);
  j.kicker_rad = truth.kicker_rad + params_.kicker_noise_rad * normal_(rng_);
  return j;
}

ImuReading SensorSimulator::imu_reading(const RobotTruth& truth, double dt_s) {
  const double rate = params_.imu_rate_hz;
  gyro_bias_ += params_.gyro_bias_random_walk * std::sqrt(dt_s) *
                Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
  ImuReading m;
  m.t = truth.t;
  const double gyro_sigma = params_.gyro_noise_density * std::sqrt(rate);
  const double accel_sigma = params_.accel_noise_density * std::sqrt(rate);
  m.gyro_radps = Eigen::Vector3d(0.0, 0.0, truth.omega_radps) + gyro_bias_ +
                 gyro_sigma * Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
  // Specific force in base_link: forward acceleration, centripetal v * omega to the left, gravity reaction
  // up.
  m.accel_mps2 = Eigen::Vector3d(truth.accel_mps2, truth.v_mps * truth.omega_radps, params_.gravity_mps2) +
                 params_.accel_bias_mps2 +
                 accel_sigma * Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
  return m;
}

void SensorSimulator::advance_to(TimeNs until, SensorBatch* batch) {
  const auto stamp = [](std::int64_t k, double rate_hz) {
    return static_cast<TimeNs>(std::llround(static_cast<double>(k) * 1e9 / rate_hz));
  };
  const double imu_dt = 1.0 / params_.imu_rate_hz;
  for (;;) {
    const TimeNs tj = stamp(next_joint_, params_.joint_rate_hz);
    const TimeNs ti = stamp(next_imu_, params_.imu_rate_hz);
    if (std::min(tj, ti) > until) break;
    if (tj <= ti) {  // joints first at equal stamps
      batch->joints.push_back(joint_reading(truth_(tj)));
      ++next_joint_;
    } else {
      const RobotTruth truth = truth_(ti);
      batch->imu.push_back(imu_reading(truth, imu_dt));
      batch->truth.push_back(truth);
      ++next_imu_;
    }
  }
}

}  // namespace msl::robot_sim
