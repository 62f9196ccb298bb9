// Navigation fuser core: wheel odometry (cumulative wheel angles) + gyro yaw rate -> planar robot pose, speed
// and gyro bias, plus the camera pose chain of paper eq. 1-2 and a pose history for lookups at image stamps.
// PX4 EKF2 style: fed samples that carry their own time stamps, never reads a clock, never logs; the state is
// a copyable object. One output per fused IMU sample (the IMU rate).
//
// Timing. Samples of each stream must have strictly increasing stamps (else kOutOfOrder). The two streams are
// merged in stamp order through a buffer: a sample is fused once it is input.fusion_delay_s older than the
// newest sample received, so outputs lag the newest input by fusion_delay_s (15 ms default) plus one IMU
// period, which is the documented maximum lag of the pose history behind the sensors. A sample that arrives
// after the filter has already passed its stamp is dropped (kOutOfOrder).
#pragma once

#include <array>
#include <cstddef>
#include <deque>
#include <optional>
#include <vector>

#include "msl/geometry/pose_history.hpp"
#include "msl/nav_fuser/params.hpp"
#include "msl/nav_fuser/planar_ekf.hpp"
#include "msl/nav_fuser/types.hpp"

namespace msl::nav_fuser {

/// T_kicker_camera from a row-major 4x4 (EuRoC T_BS convention).
using geometry::pose_from_row_major;

/// Wheel odometry of one joint interval: forward speed and yaw rate with their covariance.
struct WheelOdometry {
  Eigen::Vector2d z = Eigen::Vector2d::Zero();      ///< (v [m/s], omega [rad/s]), mean over the interval
  Eigen::Matrix2d R = Eigen::Matrix2d::Identity();  ///< covariance (quantisation + angle noise + micro-slip)
  bool at_rest = false;  ///< standing still (WheelParams::rest_window_s): z = 0 and the heading is held
};

/// Differential-drive odometry between two joint samples dt_s apart [s]: v = r (dL + dR) / (2 dt),
/// omega = r (dR - dL) / (b dt). Quantisation of q = 2 pi / ticks gives each increment variance q^2 / 6.
WheelOdometry wheel_odometry(const WheelParams& wheels, double d_left_rad, double d_right_rad, double dt_s);

class NavFuser {
 public:
  explicit NavFuser(const NavFuserParams& params = NavFuserParams{});

  /// Queues an IMU sample; returns why not when it is dropped (and counts it).
  InputStatus add_imu(const ImuSample& sample);
  /// Queues a joint sample; returns why not when it is dropped (and counts it).
  InputStatus add_joints(const JointSample& sample);

  /// Fuses, in stamp order (joints before IMU at equal stamps), every queued sample that both streams have
  /// reached (nothing older can still be accepted) or that is input.fusion_delay_s older than the newest
  /// received (a stalled stream). Appends one NavOutput per fused IMU sample to *out (not cleared)
  /// and returns how many it appended.
  std::size_t process(std::vector<NavOutput>* out);
  /// Fuses everything queued (end of a stream or of a test).
  std::size_t flush(std::vector<NavOutput>* out);

  /// Latest output (the state at the last fused IMU sample), if any.
  const std::optional<NavOutput>& latest() const { return latest_; }
  /// T_world_camera at every output; lookup() interpolates at an image stamp.
  const geometry::PoseHistory& camera_history() const { return camera_history_; }
  /// T_world_base at every output.
  const geometry::PoseHistory& base_history() const { return base_history_; }
  /// The filter itself (mean and covariance at filter_time()).
  const PlanarEkf& ekf() const { return ekf_; }
  /// Stamp the filter has been propagated to; none before the first fused sample.
  std::optional<TimeNs> filter_time() const;
  const NavDiagnostics& diagnostics() const { return diagnostics_; }
  const NavFuserParams& params() const { return params_; }
  const geometry::Pose3& T_kicker_camera() const { return T_kicker_camera_; }
  /// Back to the initial state of the parameters; counters are kept.
  void reset();

 private:
  enum Stream : int { kJointStream = 0, kImuStream = 1 };
  // What a queued item fuses; at equal stamps in this order, so the output at a stamp includes them all.
  enum class Kind : int { kWheelOdometry = 0, kJoints = 1, kImu = 2 };
  struct Pending {
    TimeNs stamp;
    Kind kind;
    JointSample joints;
    ImuSample imu;
    WheelOdometry odometry;
  };

  InputStatus admit(TimeNs stamp, Stream stream);
  void enqueue(const Pending& p);
  bool fuse_front(std::vector<NavOutput>* out);
  void ensure_initialized(TimeNs stamp);
  void predict_to(TimeNs stamp);
  void fuse_joints(const JointSample& s);
  void fuse_wheel_odometry(TimeNs stamp, const WheelOdometry& odometry);
  bool fuse_imu(const ImuSample& s, NavOutput* output);
  double kicker_at(TimeNs stamp) const;
  void start_timeline(TimeNs stamp);

  NavFuserParams params_;
  geometry::Pose3 T_kicker_camera_;
  PlanarEkf ekf_;
  bool initialized_ = false;
  TimeNs filter_time_ = 0;
  std::deque<Pending> pending_;
  bool have_newest_ = false;
  TimeNs newest_stamp_ = 0;
  std::array<bool, 2> have_last_{false, false};
  std::array<TimeNs, 2> last_stamp_{0, 0};      // last admitted stamp per stream
  std::array<int, 2> jump_count_{0, 0};         // consecutive time jumps (or stale samples) per stream
  std::optional<JointSample> odometry_anchor_;  // last admitted joint sample: start of the next interval
  std::optional<JointSample> rest_anchor_;      // first sample of the wheels' current rest (see WheelParams)
  std::optional<double> rest_heading_;          // heading held while standing still [rad]
  std::optional<JointSample> prev_joints_;      // last fused: the kicker angle
  std::optional<JointSample> prev2_joints_;     // for the kicker rate
  std::optional<TimeNs> last_imu_stamp_;
  int wheel_rejections_in_row_ = 0;
  int gyro_rejections_in_row_ = 0;
  std::optional<NavOutput> latest_;
  geometry::PoseHistory camera_history_;
  geometry::PoseHistory base_history_;
  NavDiagnostics diagnostics_;
};

}  // namespace msl::nav_fuser
