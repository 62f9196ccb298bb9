// DDS adapter of the trajectory estimator: message <-> core conversions, the pose history fed from /tf or
// /odom, and frames held back until the camera pose at their stamp is known.
#pragma once

#include <msl_msgs/msg/BallCandidateArrayPubSubTypes.h>
#include <msl_msgs/msg/BallObservationArrayPubSubTypes.h>
#include <msl_msgs/msg/BallTrackArrayPubSubTypes.h>
#include <visualization_msgs/msg/MarkerArrayPubSubTypes.h>

#include <deque>
#include <map>
#include <optional>

#include "estimator_params.hpp"
#include "msl/common/frame_gaps.hpp"
#include "msl/common/node.hpp"
#include "msl/geometry/camera_model.hpp"
#include "msl/geometry/pose_history.hpp"
#include "msl/trajectory_estimator/track_manager.hpp"

namespace msl::trajectory_estimator {

class EstimatorNode {
 public:
  EstimatorNode(runtime::Node& node, const EstimatorParams& core, const EstimatorNodeParams& settings);
  /// One line of the counters, logged at shutdown.
  std::string summary() const;

 private:
  struct PendingFrame {
    TimeNs stamp = 0;
    std::vector<BallCandidate> candidates;
    std::chrono::steady_clock::time_point received;
  };
  struct Link {
    std::string parent;
    geometry::Pose3 pose;  // T_parent_child
    TimeNs stamp = 0;
  };

  void on_candidates(const msl_msgs::msg::BallCandidateArray& msg);
  void on_camera_pose(TimeNs stamp, const geometry::Pose3& T_world_camera);
  void flush(bool force_old);
  void process(const PendingFrame& frame);
  void publish(const FrameOutput& out);
  void publish_observations(const PendingFrame& frame);
  std::optional<geometry::Pose3> camera_in_world_from_tf() const;
  /// The kicker joint angle at `stamp` from /robot/joint_states (linear between samples, held 0.1 s past the
  /// newest); none before the first sample.
  std::optional<double> kicker_at(TimeNs stamp) const;
  void update_diagnostics();

  runtime::Node& node_;
  EstimatorParams core_params_;
  EstimatorNodeParams settings_;
  TrackManager manager_;
  MotionModel marker_model_;
  geometry::PoseHistory poses_;
  std::optional<geometry::PinholeCamera> camera_;
  geometry::Pose3 camera_in_kicker_;
  std::map<std::string, Link> tf_links_;          // by child frame
  std::deque<std::pair<TimeNs, double>> kicker_;  // pose_source odom: (stamp, angle [rad]), increasing
  std::deque<PendingFrame> pending_;
  FrameGapCounter gaps_;  // candidate frames that never reached us
  std::shared_ptr<runtime::Publisher<msl_msgs::msg::BallTrackArrayPubSubType>> tracks_pub_;
  std::shared_ptr<runtime::Publisher<visualization_msgs::msg::MarkerArrayPubSubType>> markers_pub_;
  std::shared_ptr<runtime::Publisher<msl_msgs::msg::BallObservationArrayPubSubType>> observations_pub_;
};

}  // namespace msl::trajectory_estimator
