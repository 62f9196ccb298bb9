// Ball candidates in one BGR image (paper section 3.1, after Silva et al.): HSV colour segmentation,
// morphology, connected components with blob features, sub-pixel edge points along rays from each blob's
// centroid, and a robust (RANSAC + iteratively reweighted) weighted least-squares circle fit for centre and
// radius, with pixel sigmas from the fit covariance. Every plausible blob becomes a candidate; the estimator
// decides which is the ball. Pixels: u = column, v = row, (0, 0) = centre of the top-left pixel (OpenCV).
// DDS-free, no clock, no logging.
//
// Calibrated fit (when a camera model is set): off the optical axis a sphere's outline is not a circle but
// (nearly) an ellipse, so a circle through part of it (occlusion) is biased. With the model, the edge points
// become rays and the detector fits the cone the sphere subtends (axis + half-angle) in a virtual pinhole
// view centred on the ball, where that cone's outline is an exact circle; it then reports the same quantity
// as without a model: the least-squares circle through the full projected outline of that cone in the
// distorted image (msl::scene::SphereProjection::outline_*), with the fit covariance carried through.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "msl/geometry/camera_model.hpp"
#include "msl/geometry/sphere_outline.hpp"

namespace msl::ball_detector {

/// HSV window in OpenCV units (H 0..179, S and V 0..255). h_min > h_max wraps through red (e.g. 170..10).
struct HsvRange {
  int h_min = 0;
  int h_max = 22;
  int s_min = 110;
  int s_max = 255;
  int v_min = 60;
  int v_max = 255;
};

/// Detector parameters (values in config/ball_detector.yaml; loaded and validated by the node).
struct DetectorParams {
  HsvRange hsv;
  int open_kernel_px = 3;         ///< morphological opening (noise removal); 0 or 1 = off
  int close_kernel_px = 3;        ///< morphological closing (fills highlights and seams); 0 or 1 = off
  double min_area_px = 10.0;      ///< smallest blob kept [px^2] (radius ~1.8 px)
  double max_area_px = 150000.0;  ///< largest blob kept [px^2]
  int max_candidates =
      24;  ///< candidates reported per image, best score first (a crowd in ball-coloured shirts gives 10-20)
  double min_score = 0.05;     ///< candidates below are dropped
  double min_radius_px = 1.5;  ///< fitted radius range
  double max_radius_px = 240.0;
  double edge_search_inner = 0.35;  ///< rays start at this fraction of the blob radius
  double edge_search_outer = 1.6;   ///< and end at this fraction (+ 3 px)
  double min_edge_contrast =
      0.25;  ///< ball-vs-surrounding contrast an edge needs (0..1 of the blob contrast)
  int ransac_iterations = 96;
  double inlier_threshold_px =
      0.8;  ///< RANSAC/IRLS residual bound: max(this, inlier_threshold_frac * radius)
  double inlier_threshold_frac = 0.08;
  double min_inlier_fraction = 0.3;  ///< of the rays that found an edge; below: blob-only fallback candidate
  double sigma_floor_px =
      0.08;  ///< added in quadrature to the fitted sigmas: model error (motion blur, timing)
  bool calibrated_fit = true;  ///< use the camera model (cone fit) when one is set
  int cone_fit_views = 3;      ///< re-centred virtual views of the cone fit (stops early when centred)
  int outline_points = 32;     ///< cone outline points projected for the output circle
};

/// One ball candidate (fields as msl_msgs/BallCandidate plus fit details).
struct Candidate {
  double u = 0.0, v = 0.0;                    ///< fitted circle centre [px]
  double radius = 0.0;                        ///< fitted circle radius [px]
  double centre_sigma = 0.0;                  ///< 1-sigma of u and of v [px]
  double radius_sigma = 0.0;                  ///< 1-sigma of radius [px]
  cv::Rect bbox;                              ///< blob bounding box [px]
  double area = 0.0;                          ///< blob area [px^2]
  double perimeter = 0.0;                     ///< blob contour length [px]
  double circularity = 0.0;                   ///< 4 pi area / perimeter^2, clamped to [0, 1]
  double centroid_u = 0.0, centroid_v = 0.0;  ///< blob centroid [px]
  double fill_ratio = 0.0;                    ///< area / (pi radius^2)
  int edge_points = 0;                        ///< rays with an edge
  int inliers = 0;                            ///< edge points the circle explains
  double rms_residual_px = 0.0;               ///< weighted RMS distance of inliers from the circle
  bool fitted = false;      ///< false: blob-only estimate (too few edge points), large sigmas
  bool calibrated = false;  ///< centre and radius come from the cone fit through the camera model
  double score = 0.0;       ///< [0, 1] confidence that this is a ball
};

/// What happened to an input image.
enum class ImageStatus { kOk, kEmpty, kWrongType, kWrongEncoding, kTruncated };
const char* to_string(ImageStatus s);

/// Per-image diagnostics (data, not logs).
struct DetectionDiagnostics {
  ImageStatus status = ImageStatus::kOk;
  int blobs = 0;                 ///< connected components after morphology
  int rejected_size = 0;         ///< blobs outside the area range
  int rejected_fit = 0;          ///< blobs whose circle fit was implausible (radius range)
  int rejected_score = 0;        ///< below min_score or beyond max_candidates
  bool calibrated = false;       ///< the camera model was used for this image
  bool camera_mismatch = false;  ///< a camera model is set but its image size differs: not used
  int calibrated_fits = 0;       ///< fitted candidates from the cone fit
  int calibrated_fallbacks = 0;  ///< fitted candidates whose cone fit failed: image-circle fit reported
};

struct DetectionResult {
  std::vector<Candidate> candidates;  ///< best score first
  DetectionDiagnostics diagnostics;
};

/// A circle in the distorted image [px], and the least-squares circle through the projected outline of a
/// cone (for the cone a sphere subtends this is msl::scene::project_sphere's outline circle): geometry's.
using geometry::cone_outline_circle;
using geometry::ImageCircle;

/// The detector. Holds scratch buffers and the optional camera model (copyable, no state between images
/// besides them).
class BallDetector {
 public:
  explicit BallDetector(const DetectorParams& params = DetectorParams{});
  BallDetector(const DetectorParams& params, const geometry::PinholeCamera& camera);
  /// Candidates in a CV_8UC3 BGR image. Empty or wrongly typed images give no candidates and a status.
  DetectionResult detect(const cv::Mat& bgr);
  const DetectorParams& params() const { return params_; }
  /// Camera model for the calibrated fit (intrinsics + distortion, image size must match the images).
  void set_camera(const geometry::PinholeCamera& camera) { camera_ = camera; }
  /// Back to the uncalibrated fit.
  void clear_camera() { camera_.reset(); }
  const std::optional<geometry::PinholeCamera>& camera() const { return camera_; }

 private:
  bool refine(const cv::Mat& bgr, const cv::Rect& roi, const cv::Mat& blob, bool calibrated, Candidate* c,
              DetectionDiagnostics* diag);
  DetectorParams params_;
  std::optional<geometry::PinholeCamera> camera_;
  cv::Mat hsv_, mask_, blob_, open_kernel_, close_kernel_, tmp_;
  std::vector<std::vector<cv::Point>> contours_;
};

/// A BGR view of raw image bytes (sensor_msgs/Image fields); checks size, step and encoding. bgr8 is wrapped
/// without copying (valid while `data` lives); rgb8 and mono8 are converted. Never throws.
struct ImageInput {
  cv::Mat bgr;
  ImageStatus status = ImageStatus::kOk;
  std::string reason;
};
ImageInput image_from_buffer(std::uint32_t width, std::uint32_t height, std::uint32_t step,
                             const std::string& encoding, const std::uint8_t* data, std::size_t size);

/// Debug overlay: circles, centres and scores drawn on a copy of the image.
cv::Mat draw_candidates(const cv::Mat& bgr, const std::vector<Candidate>& candidates);

}  // namespace msl::ball_detector
