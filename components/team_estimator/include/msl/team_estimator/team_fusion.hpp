// Team ball: the camera frames of several robots fused in one multi-target manager. A frame is one robot's
// image: its stamp, the camera's world pose and model, and its candidates. Every measurement of the
// trajectory estimator carries its own camera position, so one TrackManager fed with every robot's frames
// fits each trajectory to the bearings of all of them: two robots seeing a lob from different sides
// triangulate its range from bearings instead of one camera's apparent radius.
// Frames arrive over the team wifi late and in any order across robots: they are held for latency_s and given
// to the manager in stamp order (on the team clock: each robot's stamps less its clock offset). A frame that
// comes after frames stamped later were released is dropped and counted. A robot that sent nothing for
// robot_timeout_s is absent (its tracks go on from the others) until it sends again. DDS-free, time passed
// in.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "msl/geometry/camera_model.hpp"
#include "msl/geometry/pose.hpp"
#include "msl/trajectory_estimator/track_manager.hpp"

namespace msl::team_estimator {

/// One robot's camera frame.
struct TeamFrame {
  std::string robot;               ///< robot name (its ROS namespace, e.g. /robot1)
  TimeNs stamp = 0;                ///< image stamp on the robot's clock [ns]
  geometry::Pose3 T_world_camera;  ///< camera pose in the world frame at the stamp
  geometry::PinholeCamera camera;  ///< the robot's camera model
  std::vector<trajectory_estimator::BallCandidate> candidates;
  double camera_yaw_rate_radps = 0.0;  ///< the camera's yaw rate at the stamp (stamp-error term of R)
  /// Covariance of the camera pose's error over [x, y, yaw] that stays over a flight (the robot's
  /// self-localisation) [m^2, m^2, rad^2]; zero = none. The fits keep each robot's share (pose_bias.hpp).
  Eigen::Matrix3d pose_covariance = Eigen::Matrix3d::Zero();
};

/// A robot of the team.
struct RobotParams {
  std::string name;             ///< as in TeamFrame::robot
  double clock_offset_s = 0.0;  ///< robot clock minus team clock (chrony / PTP residual) [s]
};

/// A robot's estimator parameters, but the EKF takes over after 20 measurements (10 frames of two robots)
/// instead of 10: the ML fit estimates each robot's pose error, the filter only considers it.
trajectory_estimator::EstimatorParams team_estimator_params();

struct TeamParams {
  std::vector<RobotParams> robots;  ///< frames of any other robot are refused and counted
  double latency_s = 0.1;           ///< frames are held this long for slower robots' frames [s]
  double robot_timeout_s = 1.0;     ///< a robot silent this long is absent [s]
  trajectory_estimator::EstimatorParams estimator = team_estimator_params();
};

struct TeamCounters {
  std::uint64_t frames_in = 0;
  std::uint64_t frames_released = 0;  ///< given to the manager
  std::uint64_t frames_late = 0;      ///< stamped before a frame already released: dropped
  std::uint64_t frames_unknown_robot = 0;
  std::uint64_t robots_lost = 0;      ///< a robot went absent (robot_timeout_s)
  std::uint64_t robots_rejoined = 0;  ///< an absent robot sent again
};

struct RobotStatus {
  std::string name;
  bool present = false;      ///< sent a frame within robot_timeout_s
  std::uint64_t frames = 0;  ///< frames released from it
  TimeNs last_arrival = 0;   ///< team clock [ns]; 0 = never
};

class TeamFusion {
 public:
  explicit TeamFusion(TeamParams params, std::uint32_t first_track_id = 1);

  /// Queues a frame that arrived at `now` (team clock). False, and counted, for an unknown robot or a frame
  /// older than what was released already.
  bool add(TeamFrame frame, TimeNs now);
  /// Gives the manager every queued frame stamped at or before now - latency_s (every one with flush), in
  /// stamp order; one output per frame. Also updates which robots are present.
  std::vector<trajectory_estimator::FrameOutput> process(TimeNs now, bool flush = false);

  std::vector<RobotStatus> robots() const;
  const TeamCounters& counters() const { return counters_; }
  const trajectory_estimator::TrackManager& manager() const { return manager_; }
  const TeamParams& params() const { return params_; }

 private:
  struct Robot {
    RobotParams params;
    RobotStatus status;
    int index = 0;  // in params.robots: the source of its pose error
  };
  TeamParams params_;
  trajectory_estimator::TrackManager manager_;
  std::map<std::string, Robot> robots_;
  std::multimap<TimeNs, TeamFrame> queue_;  // by team-clock stamp
  std::optional<TimeNs> released_;          // team-clock stamp of the last frame given to the manager
  TeamCounters counters_;
};

}  // namespace msl::team_estimator
