#include "msl/nav_fuser/nav_fuser.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace msl::nav_fuser {

namespace {
geometry::PoseHistoryParams history_params(const CameraParams& c) {
  geometry::PoseHistoryParams h;
  h.capacity = std::max<std::size_t>(2, c.history_capacity);
  h.max_gap_s = c.history_max_gap_s;
  h.max_extrapolation_s = c.history_max_extrapolation_s;
  return h;
}

constexpr double kNominalImuPeriodS = 0.005;  // noise of the very first gyro sample (no interval yet)
}  // namespace

WheelOdometry wheel_odometry(const WheelParams& w, double d_left, double d_right, double dt) {
  WheelOdometry o;
  const double r = w.radius_m;
  const double b = w.separation_m;
  o.z(0) = r * (d_left + d_right) / (2.0 * dt);
  o.z(1) = r * (d_right - d_left) / (b * dt);
  double var_quant = 0.0;
  if (w.encoder_ticks_per_rev > 0) {
    const double q = 2.0 * M_PI / static_cast<double>(w.encoder_ticks_per_rev);
    var_quant = q * q / 6.0;  // difference of two readings, each uniform in +-q/2
  }
  const double var_noise = 2.0 * w.angle_noise_rad * w.angle_noise_rad;
  const double var_l = var_quant + var_noise + std::pow(w.slip_noise_fraction * d_left, 2);
  const double var_r = var_quant + var_noise + std::pow(w.slip_noise_fraction * d_right, 2);
  Eigen::Matrix2d J;
  J << r / (2.0 * dt), r / (2.0 * dt), -r / (b * dt), r / (b * dt);
  o.R = J * Eigen::Vector2d(var_l, var_r).asDiagonal() * J.transpose();
  o.R(1, 1) += std::pow(w.yaw_rate_scale_sigma * o.z(1), 2);
  return o;
}

NavFuser::NavFuser(const NavFuserParams& params)
    : params_(params),
      T_kicker_camera_(pose_from_row_major(params.camera.T_kicker_camera)),
      camera_history_(history_params(params.camera)),
      base_history_(history_params(params.camera)) {}

void NavFuser::reset() {
  NavDiagnostics keep = diagnostics_;
  *this = NavFuser(params_);
  diagnostics_ = keep;
}

std::optional<TimeNs> NavFuser::filter_time() const {
  if (!initialized_) return std::nullopt;
  return filter_time_;
}

InputStatus NavFuser::admit(TimeNs stamp, Stream stream) {
  const int accept_after = std::max(1, params_.input.time_jump_accept_count);
  if (have_newest_) {
    const TimeNs jump = from_seconds(params_.input.max_forward_jump_s);
    const TimeNs age = from_seconds(params_.input.max_age_s);
    const bool jumped = stamp > newest_stamp_ + jump;
    const bool stale = stamp < newest_stamp_ - age;
    if (jumped || stale) {
      // A lone bad stamp is dropped; a stream that keeps arriving on another timeline (sensor restart,
      // dataset loop) starts a new one instead of being locked out.
      if (++jump_count_[stream] < accept_after) {
        if (jumped) {
          ++diagnostics_.rejected_time_jump;
          return InputStatus::kTimeJump;
        }
        ++diagnostics_.rejected_stale;
        return InputStatus::kStale;
      }
      start_timeline(stamp);
      ++diagnostics_.timeline_resets;
    }
  }
  jump_count_[stream] = 0;
  if ((have_last_[stream] && stamp <= last_stamp_[stream]) || (initialized_ && stamp < filter_time_)) {
    ++diagnostics_.rejected_out_of_order;
    return InputStatus::kOutOfOrder;
  }
  have_last_[stream] = true;
  last_stamp_[stream] = stamp;
  if (!have_newest_ || stamp > newest_stamp_) newest_stamp_ = stamp;
  have_newest_ = true;
  return InputStatus::kAccepted;
}

void NavFuser::start_timeline(TimeNs stamp) {
  pending_.clear();
  have_last_ = {false, false};
  jump_count_ = {0, 0};
  odometry_anchor_.reset();
  rest_anchor_.reset();
  rest_heading_.reset();
  prev_joints_.reset();
  prev2_joints_.reset();
  last_imu_stamp_.reset();
  newest_stamp_ = stamp;
  if (initialized_) filter_time_ = stamp;  // keep the state; the new timeline continues it
  camera_history_.clear();
  base_history_.clear();
}

InputStatus NavFuser::add_imu(const ImuSample& sample) {
  ++diagnostics_.imu_received;
  // The accelerometer is not fused, but a sample with a non-finite one is broken as a whole.
  if (!sample.gyro_radps.allFinite() || !sample.accel_mps2.allFinite() || !stamp_in_range(sample.stamp)) {
    ++diagnostics_.rejected_non_finite;
    return InputStatus::kNonFinite;
  }
  const InputStatus status = admit(sample.stamp, kImuStream);
  if (status == InputStatus::kAccepted)
    enqueue(Pending{sample.stamp, Kind::kImu, JointSample{}, sample, WheelOdometry{}});
  return status;
}

InputStatus NavFuser::add_joints(const JointSample& sample) {
  ++diagnostics_.joints_received;
  if (!std::isfinite(sample.left_wheel_rad) || !std::isfinite(sample.right_wheel_rad) ||
      !std::isfinite(sample.kicker_rad) || !stamp_in_range(sample.stamp)) {
    ++diagnostics_.rejected_non_finite;
    return InputStatus::kNonFinite;
  }
  const InputStatus status = admit(sample.stamp, kJointStream);
  if (status != InputStatus::kAccepted) return status;
  // The wheel increments over an interval give the mean speed and yaw rate over it, which is the rate at its
  // middle: fused there, not at its end (at 1.2 rad/s of turn, fusing at the end lagged the heading 2.7 mrad
  // behind the truth over a 200 Hz interval's half).
  const WheelParams& w = params_.wheels;
  const double rest_tolerance = w.encoder_ticks_per_rev > 0
                                    ? 1.01 * 2.0 * M_PI / static_cast<double>(w.encoder_ticks_per_rev)
                                    : 3.0 * std::sqrt(2.0) * w.angle_noise_rad;
  if (!rest_anchor_ || std::abs(sample.left_wheel_rad - rest_anchor_->left_wheel_rad) > rest_tolerance ||
      std::abs(sample.right_wheel_rad - rest_anchor_->right_wheel_rad) > rest_tolerance)
    rest_anchor_ = sample;
  const bool at_rest =
      w.rest_window_s > 0.0 && to_seconds(sample.stamp - rest_anchor_->stamp) >= w.rest_window_s;
  if (odometry_anchor_) {
    const JointSample& a = *odometry_anchor_;
    const double dt = to_seconds(sample.stamp - a.stamp);
    if (dt > w.max_gap_s) {
      ++diagnostics_.joint_gaps;
    } else if (dt > 0.0) {
      WheelOdometry odometry = wheel_odometry(w, sample.left_wheel_rad - a.left_wheel_rad,
                                              sample.right_wheel_rad - a.right_wheel_rad, dt);
      if (at_rest) {
        odometry.z.setZero();
        odometry.R = Eigen::Vector2d(w.rest_speed_sigma_mps * w.rest_speed_sigma_mps,
                                     w.rest_rate_sigma_radps * w.rest_rate_sigma_radps)
                         .asDiagonal();
        odometry.at_rest = true;
      }
      enqueue(Pending{a.stamp + (sample.stamp - a.stamp) / 2, Kind::kWheelOdometry, JointSample{},
                      ImuSample{}, odometry});
    }
  }
  odometry_anchor_ = sample;
  enqueue(Pending{sample.stamp, Kind::kJoints, sample, ImuSample{}, WheelOdometry{}});
  return status;
}

void NavFuser::enqueue(const Pending& p) {
  // Sorted by (stamp, kind): wheel odometry and joints before IMU at equal stamps, so the output at that
  // stamp includes them.
  const auto pos =
      std::upper_bound(pending_.begin(), pending_.end(), p, [](const Pending& a, const Pending& b) {
        return a.stamp < b.stamp || (a.stamp == b.stamp && a.kind < b.kind);
      });
  pending_.insert(pos, p);
}

std::size_t NavFuser::process(std::vector<NavOutput>* out) {
  std::size_t n = 0;
  // Each stream is accepted in stamp order only, so once both have reached a stamp nothing older can come:
  // fuse up to there at once. The reorder window bounds the wait when one stream stalls.
  TimeNs limit = newest_stamp_ - from_seconds(params_.input.fusion_delay_s);
  if (have_last_[kImuStream] && have_last_[kJointStream])
    limit = std::max(limit, std::min(last_stamp_[kImuStream], last_stamp_[kJointStream]));
  const auto max_buffered = static_cast<std::size_t>(std::max(1, params_.input.max_buffered));
  while (!pending_.empty()) {
    const bool due = pending_.front().stamp <= limit;
    const bool overflow = pending_.size() > max_buffered;
    if (!due && !overflow) break;
    if (!due) ++diagnostics_.buffer_overflows;
    if (fuse_front(out)) ++n;
  }
  return n;
}

std::size_t NavFuser::flush(std::vector<NavOutput>* out) {
  std::size_t n = 0;
  while (!pending_.empty())
    if (fuse_front(out)) ++n;
  return n;
}

bool NavFuser::fuse_front(std::vector<NavOutput>* out) {
  const Pending p = pending_.front();
  pending_.pop_front();
  if (p.kind == Kind::kWheelOdometry) {
    fuse_wheel_odometry(p.stamp, p.odometry);
    return false;
  }
  if (p.kind == Kind::kJoints) {
    fuse_joints(p.joints);
    return false;
  }
  NavOutput output;
  if (!fuse_imu(p.imu, &output)) return false;
  if (out) out->push_back(output);
  return true;
}

void NavFuser::ensure_initialized(TimeNs stamp) {
  if (initialized_) return;
  const InitialParams& i = params_.initial;
  StateVector x = StateVector::Zero();
  x(kX) = i.x_m;
  x(kY) = i.y_m;
  x(kTheta) = wrap_angle(i.theta_rad);
  x(kGyroBias) = params_.gyro.initial_bias_radps;
  StateVector sigma;
  sigma << i.sigma_xy_m, i.sigma_xy_m, i.sigma_theta_rad, i.sigma_v_mps, i.sigma_omega_radps,
      params_.gyro.initial_bias_sigma_radps;
  ekf_ = PlanarEkf(x, sigma.cwiseProduct(sigma).asDiagonal());
  filter_time_ = stamp;
  initialized_ = true;
}

void NavFuser::predict_to(TimeNs stamp) {
  if (stamp <= filter_time_) return;
  ekf_.predict(to_seconds(stamp - filter_time_), params_.process, params_.gyro.bias_random_walk);
  filter_time_ = stamp;
}

void NavFuser::fuse_wheel_odometry(TimeNs stamp, const WheelOdometry& odo) {
  ensure_initialized(stamp);
  predict_to(stamp);
  const bool force = wheel_rejections_in_row_ >= params_.gating.max_consecutive_wheel_rejections;
  const UpdateResult r = ekf_.update_wheel(odo.z, odo.R, params_.gating.wheel_chi2, force);
  diagnostics_.last_wheel_nis = r.nis;
  if (r.accepted) {
    ++diagnostics_.joints_fused;
    diagnostics_.wheel_nis_sum += r.nis;
    if (force) ++diagnostics_.wheel_forced;
    wheel_rejections_in_row_ = 0;
  } else {
    ++diagnostics_.wheel_gated;
    ++wheel_rejections_in_row_;
  }
  if (!odo.at_rest || !r.accepted) {
    rest_heading_.reset();
    return;
  }
  if (!rest_heading_) rest_heading_ = ekf_.x()(kTheta);
  const double sigma = params_.wheels.rest_heading_sigma_rad;
  if (ekf_.update_heading(*rest_heading_, sigma * sigma, params_.gating.wheel_chi2, false).accepted)
    ++diagnostics_.wheel_at_rest;
}

void NavFuser::fuse_joints(const JointSample& s) {
  ensure_initialized(s.stamp);
  predict_to(s.stamp);
  prev2_joints_ = prev_joints_;
  prev_joints_ = s;
}

bool NavFuser::fuse_imu(const ImuSample& s, NavOutput* output) {
  ensure_initialized(s.stamp);
  predict_to(s.stamp);
  double dt = kNominalImuPeriodS;
  if (last_imu_stamp_) dt = std::clamp(to_seconds(s.stamp - *last_imu_stamp_), 1e-4, params_.gyro.max_gap_s);
  last_imu_stamp_ = s.stamp;
  const double r = params_.gyro.noise_density * params_.gyro.noise_density / dt;
  const bool force = gyro_rejections_in_row_ >= params_.gating.max_consecutive_gyro_rejections;
  const UpdateResult u = ekf_.update_gyro(s.gyro_radps.z(), r, params_.gating.gyro_chi2, force);
  diagnostics_.last_gyro_nis = u.nis;
  if (u.accepted) {
    ++diagnostics_.imu_fused;
    diagnostics_.gyro_nis_sum += u.nis;
    if (force) ++diagnostics_.gyro_forced;
    gyro_rejections_in_row_ = 0;
  } else {
    ++diagnostics_.gyro_gated;
    ++gyro_rejections_in_row_;
  }

  NavOutput& o = *output;
  o.stamp = s.stamp;
  o.state = ekf_.x();
  o.covariance = ekf_.P();
  o.kicker_rad = kicker_at(s.stamp);
  const geometry::PlanarPose robot{o.state(kX), o.state(kY), o.state(kTheta)};
  o.T_world_base =
      geometry::Pose3(geometry::yaw_rotation(robot.theta_rad), Eigen::Vector3d(robot.x_m, robot.y_m, 0));
  o.T_base_kicker = geometry::Pose3(geometry::yaw_rotation(o.kicker_rad), Eigen::Vector3d::Zero());
  o.T_world_camera = geometry::camera_pose_in_world(robot, o.kicker_rad, T_kicker_camera_);
  base_history_.insert(s.stamp, o.T_world_base);
  if (prev_joints_)
    camera_history_.insert(s.stamp, o.T_world_camera);  // no camera pose before a kicker angle
  latest_ = o;
  return true;
}

double NavFuser::kicker_at(TimeNs stamp) const {
  if (!prev_joints_) return 0.0;
  const JointSample& b = *prev_joints_;
  if (!prev2_joints_ || b.stamp <= prev2_joints_->stamp) return b.kicker_rad;
  const JointSample& a = *prev2_joints_;
  const double span = to_seconds(b.stamp - a.stamp);
  if (span > params_.wheels.max_gap_s) return b.kicker_rad;
  // Extrapolate with the last rate, at most one joint interval ahead.
  const double ahead = std::min(to_seconds(stamp - b.stamp), span);
  return b.kicker_rad + (b.kicker_rad - a.kicker_rad) / span * ahead;
}

}  // namespace msl::nav_fuser
