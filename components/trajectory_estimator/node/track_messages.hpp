// Track outputs as messages: /ball/tracks (msl_msgs/BallTrackArray) and /ball/markers (the predicted
// trajectory and the impact ellipse per track), shared by the robot's estimator and the team estimator.
#pragma once

#include <msl_msgs/msg/BallTrackArrayPubSubTypes.h>
#include <visualization_msgs/msg/MarkerArrayPubSubTypes.h>

#include <string>

#include "msl/geometry/pose.hpp"
#include "msl/trajectory_estimator/motion_model.hpp"
#include "msl/trajectory_estimator/track_manager.hpp"

namespace msl::trajectory_estimator {

/// A pose from a message's rotation (normalised) and translation; shared with the team estimator.
geometry::Pose3 from_msg(const geometry_msgs::msg::Quaternion& q, double x, double y, double z);
geometry_msgs::msg::Point point(double x, double y, double z);
msl_msgs::msg::BallTrack to_msg(const TrackOutput& track);
/// Both messages of one processed frame (stamped with its image stamp, frame world_frame); markers start
/// with a DELETEALL.
void track_messages(const FrameOutput& out, const std::string& world_frame, const MotionModel& model,
                    const EstimatorParams& core, int marker_points, msl_msgs::msg::BallTrackArray* tracks,
                    visualization_msgs::msg::MarkerArray* markers);

}  // namespace msl::trajectory_estimator
