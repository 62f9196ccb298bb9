// DDS adapter of the ball detector: /camera/image_raw -> /ball/candidates (+ optional /ball/debug_image). The
// latched /camera/camera_info gives the core its camera model (calibrated cone fit); until it arrives, images
// get the uncalibrated circle fit and are counted as frames_uncalibrated.
#pragma once

#include <msl_msgs/msg/BallCandidateArrayPubSubTypes.h>
#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>

#include <memory>
#include <string>

#include "msl/ball_detector/ball_detector.hpp"
#include "msl/common/frame_gaps.hpp"
#include "msl/common/node.hpp"

namespace msl::ball_detector {

/// Node parameters: the core's plus topics and the debug overlay.
struct NodeConfig {
  DetectorParams detector;
  std::string camera_id = "cam0";
  bool publish_debug_image = false;
  bool use_camera_info = true;  ///< calibrated fit with the model from camera_info (false: never)
  std::string image_topic = topics::kImageRaw.name;
  std::string camera_info_topic = topics::kCameraInfo.name;
  std::string candidates_topic = topics::kBallCandidates.name;
  std::string debug_topic = "/ball/debug_image";
};

/// Declares every key of config/ball_detector.yaml bound to `config` (the one loader of this component).
void declare_parameters(params::ParameterSet& params, NodeConfig* config);

class BallDetectorNode {
 public:
  BallDetectorNode(runtime::Node& node, const NodeConfig& config);
  /// One image: detect, publish; bad images are dropped and counted.
  void on_image(const sensor_msgs::msg::Image& image);
  /// Camera model for the calibrated fit (plumb_bob or no distortion); unusable ones are counted and ignored.
  void on_camera_info(const sensor_msgs::msg::CameraInfo& info);

 private:
  runtime::Node& node_;
  NodeConfig config_;
  BallDetector detector_;
  std::shared_ptr<runtime::Publisher<msl_msgs::msg::BallCandidateArrayPubSubType>> candidates_pub_;
  std::shared_ptr<runtime::Publisher<sensor_msgs::msg::ImagePubSubType>> debug_pub_;
  std::uint64_t frames_ = 0;
  FrameGapCounter gaps_;  // frames that never reached us (camera drops, a full queue under load)
  msl_msgs::msg::BallCandidateArray out_;
};

}  // namespace msl::ball_detector
