// All parameters of the nav fuser core, with in-code defaults. config/nav_fuser.yaml carries the same keys
// (nested the same way); the node's loader (node/nav_fuser_params.cpp) is the only code that reads YAML.
#pragma once

#include <array>
#include <cstdint>

namespace msl::nav_fuser {

/// Differential-drive wheelbase and encoders. YAML section `wheels`.
struct WheelParams {
  double radius_m = 0.05;                      ///< wheel radius [m]
  double separation_m = 0.40;                  ///< distance between the two wheel contact points [m]
  std::uint32_t encoder_ticks_per_rev = 4096;  ///< encoder resolution; 0 = continuous (no quantisation)
  double angle_noise_rad = 2e-4;  ///< white noise on each reported wheel angle, beyond quantisation [rad]
  double slip_noise_fraction = 0.002;  ///< extra sigma of a wheel increment as a fraction of it (micro-slip)
  double yaw_rate_scale_sigma =
      0.02;                ///< extra sigma of the wheel yaw rate as a fraction of it (separation
                           ///< error, tyre scrub in turns): keeps spins from biasing the gyro bias
  double max_gap_s = 0.2;  ///< joint samples further apart only re-anchor odometry [s]
  /// Standing still: both wheels within one encoder tick (continuous encoders: 3 angle-noise sigmas) of where
  /// they were this long ago. The wheel update is then a zero speed and yaw rate, and the heading is held at
  /// its value when the rest began (PX4 EKF2's zero-innovation heading update at rest), with the sigmas
  /// below: otherwise the gyro carries the heading between wheel samples and it drifts with the bias error
  /// (9.6 mrad in a 30-min soak). 0 = never.
  double rest_window_s = 0.25;
  double rest_rate_sigma_radps = 1e-4;   ///< sigma of the zero yaw rate fused while standing still [rad/s]
  double rest_speed_sigma_mps = 1e-3;    ///< sigma of the zero speed fused while standing still [m/s]
  double rest_heading_sigma_rad = 1e-4;  ///< sigma of the held heading fused while standing still [rad]
};

/// Gyroscope (z axis of the IMU, assumed aligned with base_link z). YAML section `gyro`.
struct GyroParams {
  double noise_density =
      1.7e-4;  ///< white rate noise [rad/s/sqrt(Hz)]; per-sample sigma = density*sqrt(rate)
  double bias_random_walk = 2e-5;          ///< bias random walk [rad/s^2/sqrt(Hz)]
  double initial_bias_radps = 0.0;         ///< bias at start [rad/s]
  double initial_bias_sigma_radps = 0.02;  ///< 1-sigma of the initial bias [rad/s]
  double max_gap_s = 0.1;                  ///< sample interval used for the noise is clamped to this [s]
};

/// Motion model: constant forward speed and yaw rate driven by white acceleration noise. YAML section
/// `process`.
struct ProcessParams {
  double accel_sigma_mps2 = 0.5;        ///< PSD sqrt of forward acceleration [m/s^2/sqrt(Hz)]
  double yaw_accel_sigma_radps2 = 1.0;  ///< PSD sqrt of yaw acceleration [rad/s^2/sqrt(Hz)]
};

/// Initial state (world frame) and its 1-sigma uncertainty. YAML section `initial`.
struct InitialParams {
  double x_m = 0.0;                ///< base_link x in world [m]
  double y_m = 0.0;                ///< base_link y in world [m]
  double theta_rad = 0.0;          ///< heading about world z [rad]
  double sigma_xy_m = 0.01;        ///< position sigma per axis [m]
  double sigma_theta_rad = 0.005;  ///< heading sigma [rad]
  double sigma_v_mps = 0.1;        ///< forward speed sigma (speed starts at 0) [m/s]
  double sigma_omega_radps = 0.1;  ///< yaw rate sigma (rate starts at 0) [rad/s]
};

/// Outlier rejection. YAML section `gating`.
struct GatingParams {
  double wheel_chi2 = 13.82;  ///< Mahalanobis^2 gate of the 2-dof wheel update (13.82 = 99.9 %)
  double gyro_chi2 = 1e4;     ///< Mahalanobis^2 gate of the 1-dof gyro update: glitches only (100 sigma). The
                              ///< gyro is the yaw reference; a tight gate here lets one bad wheel update lock
                              ///< the gyro out
  int max_consecutive_wheel_rejections = 100;  ///< after this many rejected wheel samples in a row, the next
                                               ///< one is fused ungated (no lock-out after a heading jump)
  int max_consecutive_gyro_rejections = 50;    ///< the same for the gyro
};

/// Input ordering and staleness. YAML section `input`.
struct InputParams {
  double fusion_delay_s = 0.015;  ///< reorder window: a sample is fused once both streams reached its stamp,
                                  ///< at the latest when it is this much older than the newest input [s]
  double max_age_s = 0.5;         ///< samples older than the newest one by more than this are stale [s]
  double max_forward_jump_s = 1.0;  ///< a sample this far ahead of the newest is a time jump and dropped [s]
  int time_jump_accept_count = 5;   ///< that many consecutive jumped samples of one stream: new timeline
  int max_buffered = 256;           ///< pending samples kept; the oldest is fused early beyond this
};

/// Camera mount and pose history. YAML section `camera`.
struct CameraParams {
  /// T_kicker_camera, row-major 4x4 (EuRoC T_BS: camera optical frame -> kicker frame). Default: the default
  /// robot's (config/robots/default.yaml): 0.2 m forward, 0.7 m up, looking along kicker x, pitched up 12
  /// deg.
  std::array<double, 16> T_kicker_camera{0.0,
                                         0.20791169081775934,
                                         0.97814760073380569,
                                         0.2,  //
                                         -1.0,
                                         0.0,
                                         0.0,
                                         0.0,  //
                                         0.0,
                                         -0.97814760073380569,
                                         0.20791169081775934,
                                         0.7,  //
                                         0.0,
                                         0.0,
                                         0.0,
                                         1.0};
  std::uint32_t history_capacity = 512;  ///< poses kept (at the IMU rate: 2.56 s at 200 Hz)
  double history_max_gap_s = 0.1;        ///< lookups between samples further apart fail [s]
  double history_max_extrapolation_s =
      0.02;  ///< lookups beyond the newest pose by up to this extrapolate [s]
};

/// Everything the core needs.
struct NavFuserParams {
  WheelParams wheels;
  GyroParams gyro;
  ProcessParams process;
  InitialParams initial;
  GatingParams gating;
  InputParams input;
  CameraParams camera;
};

}  // namespace msl::nav_fuser
