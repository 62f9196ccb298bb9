#include "ball_detector_node.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <vector>

#include "msl/common/ros_time.hpp"

namespace msl::ball_detector {

void declare_parameters(params::ParameterSet& p, NodeConfig* c) {
  DetectorParams& d = c->detector;
  p.declare("camera_id", &c->camera_id, "camera name copied into BallCandidateArray.camera_id");
  p.declare("publish_debug_image", &c->publish_debug_image,
            "publish /ball/debug_image with the candidates drawn");
  p.declare("use_camera_info", &c->use_camera_info,
            "calibrated (cone) fit with the camera model from camera_info; until it arrives, or false: "
            "uncalibrated circle fit");
  p.declare("topics.image", &c->image_topic, "input sensor_msgs/Image topic");
  p.declare("topics.camera_info", &c->camera_info_topic, "camera model (sensor_msgs/CameraInfo, latched)");
  p.declare("topics.candidates", &c->candidates_topic, "output msl_msgs/BallCandidateArray topic");
  p.declare("topics.debug_image", &c->debug_topic, "debug overlay topic");
  p.declare("hsv.h_min", &d.hsv.h_min, "hue lower bound [OpenCV 0..179]; h_min > h_max wraps through red")
      .range(0, 179);
  p.declare("hsv.h_max", &d.hsv.h_max, "hue upper bound [0..179]").range(0, 179);
  p.declare("hsv.s_min", &d.hsv.s_min, "saturation lower bound [0..255]").range(0, 255);
  p.declare("hsv.s_max", &d.hsv.s_max, "saturation upper bound [0..255]").range(0, 255);
  p.declare("hsv.v_min", &d.hsv.v_min, "value lower bound [0..255]").range(0, 255);
  p.declare("hsv.v_max", &d.hsv.v_max, "value upper bound [0..255]").range(0, 255);
  p.declare("morphology.open_kernel_px", &d.open_kernel_px, "opening kernel size [px]; 0/1 = off")
      .range(0, 31);
  p.declare("morphology.close_kernel_px", &d.close_kernel_px, "closing kernel size [px]; 0/1 = off")
      .range(0, 31);
  p.declare("blob.min_area_px", &d.min_area_px, "smallest blob [px^2]").range(1, 1e7);
  p.declare("blob.max_area_px", &d.max_area_px, "largest blob [px^2]").range(1, 1e7);
  p.declare("max_candidates", &d.max_candidates, "candidates per image, best first").range(1, 100);
  p.declare("min_score", &d.min_score, "lowest candidate score reported [0..1]").range(0, 1);
  p.declare("fit.min_radius_px", &d.min_radius_px, "smallest fitted radius [px]").range(0.5, 1000);
  p.declare("fit.max_radius_px", &d.max_radius_px, "largest fitted radius [px]").range(1, 5000);
  p.declare("fit.edge_search_inner", &d.edge_search_inner,
            "edge rays start at this fraction of the blob radius")
      .range(0, 1);
  p.declare("fit.edge_search_outer", &d.edge_search_outer, "edge rays end at this fraction (+3 px)")
      .range(1, 5);
  p.declare("fit.min_edge_contrast", &d.min_edge_contrast, "edge contrast needed (fraction of blob contrast)")
      .range(0, 1);
  p.declare("fit.ransac_iterations", &d.ransac_iterations, "RANSAC circle hypotheses per blob")
      .range(0, 10000);
  p.declare("fit.inlier_threshold_px", &d.inlier_threshold_px, "inlier bound [px] (or the fraction below)")
      .range(0.1, 50);
  p.declare("fit.inlier_threshold_frac", &d.inlier_threshold_frac, "inlier bound as a fraction of the radius")
      .range(0, 1);
  p.declare("fit.min_inlier_fraction", &d.min_inlier_fraction, "inlier share needed for a fitted candidate")
      .range(0, 1);
  p.declare("fit.sigma_floor_px", &d.sigma_floor_px, "added in quadrature to fitted sigmas [px]")
      .range(0, 10);
  p.declare("fit.cone_fit_views", &d.cone_fit_views,
            "calibrated fit: re-centred virtual views (stops early once centred)")
      .range(1, 10);
  p.declare("fit.outline_points", &d.outline_points,
            "calibrated fit: cone outline points projected for the reported circle")
      .range(8, 360);
}

BallDetectorNode::BallDetectorNode(runtime::Node& node, const NodeConfig& config)
    : node_(node), config_(config), detector_(config.detector) {
  candidates_pub_ = node_.create_publisher<msl_msgs::msg::BallCandidateArrayPubSubType>(
      config_.candidates_topic, topics::kBallCandidates.qos);
  if (config_.publish_debug_image) {
    debug_pub_ =
        node_.create_publisher<sensor_msgs::msg::ImagePubSubType>(config_.debug_topic, qos::sensor_data(1));
  }
  for (const char* k :
       {"frames_received", "frames_processed", "frames_dropped_empty", "frames_dropped_encoding",
        "frames_dropped_truncated", "candidates_published", "frames_uncalibrated",
        "frames_camera_size_mismatch", "calibrated_fits", "calibrated_fit_fallbacks", "camera_info_received",
        "camera_info_rejected", "frames_missed"}) {
    node_.diagnostics().increment(k, 0);
  }
  node_.diagnostics().set("camera_model", config_.use_camera_info ? "waiting for camera_info" : "off");
  if (config_.use_camera_info) {
    node_.create_subscription<sensor_msgs::msg::CameraInfoPubSubType>(
        config_.camera_info_topic, topics::kCameraInfo.qos,
        [this](const sensor_msgs::msg::CameraInfo& info, const runtime::SampleMeta&) {
          on_camera_info(info);
        });
  }
  node_.diagnostics().set_status(runtime::Level::kOk, "waiting for images");
}

void BallDetectorNode::on_camera_info(const sensor_msgs::msg::CameraInfo& info) {
  auto& diag = node_.diagnostics();
  diag.increment("camera_info_received");
  const std::vector<double> d(info.d().begin(), info.d().end());
  auto checked =
      geometry::camera_from_info(info.width(), info.height(), info.k(), d, info.distortion_model());
  if (!checked.camera) {
    diag.increment("camera_info_rejected");
    node_.log().warn("camera_info ignored (" + checked.reason + "): uncalibrated fit");
    return;
  }
  const auto& k = info.k();
  const bool first = !detector_.camera();
  detector_.set_camera(*checked.camera);
  diag.set("camera_model", std::to_string(info.width()) + "x" + std::to_string(info.height()) + " fx " +
                               std::to_string(k[0]) + " k1 " + std::to_string(d[0]));
  if (first) {
    node_.log().info("camera model from camera_info (" + std::to_string(info.width()) + "x" +
                     std::to_string(info.height()) + ", fx " + std::to_string(k[0]) + "): calibrated fit");
  }
}

void BallDetectorNode::on_image(const sensor_msgs::msg::Image& image) {
  auto& diag = node_.diagnostics();
  diag.increment("frames_received");
  diag.increment("frames_missed", gaps_.add(runtime::from_ros_time(image.header().stamp())));
  const ImageInput in = image_from_buffer(image.width(), image.height(), image.step(), image.encoding(),
                                          image.data().data(), image.data().size());
  if (in.status != ImageStatus::kOk) {
    diag.increment(std::string("frames_dropped_") + (in.status == ImageStatus::kWrongEncoding ? "encoding"
                                                     : in.status == ImageStatus::kTruncated   ? "truncated"
                                                                                              : "empty"));
    diag.set_status(runtime::Level::kWarn, "dropped an image: " + in.reason);
    node_.log().warn("dropped image: " + in.reason);
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const DetectionResult result = detector_.detect(in.bgr);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!result.diagnostics.calibrated) diag.increment("frames_uncalibrated");
  if (result.diagnostics.camera_mismatch) {
    if (diag.counter("frames_camera_size_mismatch") == 0) {
      node_.log().warn("camera_info size " + std::to_string(detector_.camera()->intrinsics().width_px) + "x" +
                       std::to_string(detector_.camera()->intrinsics().height_px) + " differs from image " +
                       std::to_string(in.bgr.cols) + "x" + std::to_string(in.bgr.rows) +
                       ": uncalibrated fit");
    }
    diag.increment("frames_camera_size_mismatch");
  }
  diag.increment("calibrated_fits", static_cast<std::uint64_t>(result.diagnostics.calibrated_fits));
  diag.increment("calibrated_fit_fallbacks",
                 static_cast<std::uint64_t>(result.diagnostics.calibrated_fallbacks));
  out_.header(image.header());
  out_.camera_id(config_.camera_id);
  out_.frame_index(frames_++);
  out_.candidates().clear();
  for (const Candidate& c : result.candidates) {
    msl_msgs::msg::BallCandidate m;
    m.u(c.u);
    m.v(c.v);
    m.radius(c.radius);
    m.radius_sigma(c.radius_sigma);
    m.centre_sigma(c.centre_sigma);
    m.bbox_x(static_cast<std::uint32_t>(c.bbox.x));
    m.bbox_y(static_cast<std::uint32_t>(c.bbox.y));
    m.bbox_width(static_cast<std::uint32_t>(c.bbox.width));
    m.bbox_height(static_cast<std::uint32_t>(c.bbox.height));
    m.area(c.area);
    m.perimeter(c.perimeter);
    m.circularity(c.circularity);
    m.score(c.score);
    out_.candidates().push_back(m);
  }
  candidates_pub_->publish(out_);
  diag.increment("frames_processed");
  diag.increment("candidates_published", result.candidates.size());
  diag.set("last_detect_ms", std::to_string(ms));
  diag.set("last_blobs", std::to_string(result.diagnostics.blobs));
  diag.set_status(runtime::Level::kOk,
                  result.diagnostics.calibrated ? "detecting (calibrated fit)"
                  : detector_.camera()
                      ? "detecting (uncalibrated fit: camera_info size differs from the image)"
                  : config_.use_camera_info ? "detecting (uncalibrated fit: no camera_info yet)"
                                            : "detecting (uncalibrated fit)");
  if (debug_pub_) {
    const cv::Mat overlay = draw_candidates(in.bgr, result.candidates);
    sensor_msgs::msg::Image dbg;
    dbg.header(image.header());
    dbg.height(static_cast<std::uint32_t>(overlay.rows));
    dbg.width(static_cast<std::uint32_t>(overlay.cols));
    dbg.encoding("bgr8");
    dbg.step(static_cast<std::uint32_t>(overlay.cols * 3));
    dbg.data().resize(overlay.total() * 3);
    for (int r = 0; r < overlay.rows; ++r) {
      std::memcpy(dbg.data().data() + static_cast<std::size_t>(r) * overlay.cols * 3, overlay.ptr(r),
                  static_cast<std::size_t>(overlay.cols) * 3);
    }
    debug_pub_->publish(dbg);
  }
}

}  // namespace msl::ball_detector
