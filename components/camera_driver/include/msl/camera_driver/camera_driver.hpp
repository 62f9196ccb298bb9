// Camera sources and calibration, DDS-free: V4L2 device, video file, dataset folder (DATASET.md cam0) and the
// synthetic renderer. Sources never read a clock: the caller passes `now` where a device needs it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "msl/common/time.hpp"
#include "msl/robot_description/robot_description.hpp"

namespace msl::camera_driver {

/// A source that cannot start (missing file or device, unreadable calibration): a clear startup error.
class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Pinhole + radial-tangential calibration (sensor_msgs/CameraInfo "plumb_bob").
struct CameraCalibration {
  int width = 640, height = 480;
  double fx = 554.0, fy = 554.0, cx = 320.0, cy = 240.0;
  std::vector<double> distortion{0, 0, 0, 0, 0};  ///< k1, k2, p1, p2, k3
};

/// OpenCV calibration YAML/XML (camera_matrix, distortion_coefficients, image_width, image_height).
CameraCalibration load_opencv_calibration(const std::string& path);
/// DATASET.md cam0/sensor.yaml (EuRoC keys; the %YAML:1.0 line is skipped).
CameraCalibration load_euroc_camera_yaml(const std::string& path);
/// The calibration of a robot description's camera.
CameraCalibration calibration_of(const robot_description::Camera& camera);

/// One image with its exposure mid-point stamp.
struct Frame {
  cv::Mat bgr;              ///< CV_8UC3
  TimeNs stamp = 0;         ///< exposure mid-point [ns, same clock as the deployment]
  std::uint64_t index = 0;  ///< frame counter of the source
};

enum class ReadStatus {
  kFrame,         ///< a frame was read
  kEnd,           ///< no more frames (file or dataset finished)
  kSkipped,       ///< one frame was unreadable (corrupt PNG, decode error) and is skipped; try again
  kDisconnected,  ///< the device stopped delivering; reopen() with backoff
  kFailed,  ///< the source cannot go on (truncated or corrupt file, stamps exhausted): an error, no more
            ///< frames
};

struct ReadResult {
  ReadStatus status = ReadStatus::kFrame;
  std::string message;  ///< why, for logs and diagnostics
};

/// A camera. read() may block (devices); next_stamp() tells paced sources when the next frame is due.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Reads the next frame; `now` stamps device frames.
  virtual ReadResult read(TimeNs now, Frame* out) = 0;
  /// Stamp of the next frame if known in advance (dataset, video with timestamps, synthetic).
  virtual std::optional<TimeNs> next_stamp() const { return std::nullopt; }
  /// Skips the next frame without producing it (a paced caller that fell behind).
  virtual void skip() {
    Frame f;
    read(0, &f);
  }
  /// Reopens a device after a disconnect; false if it is still gone.
  virtual bool reopen() { return false; }
  /// Calibration shipped with the source (dataset sensor.yaml, scenario camera), if any.
  virtual std::optional<CameraCalibration> calibration() const { return std::nullopt; }
  virtual std::string describe() const = 0;
};

/// DATASET.md cam0 folder (the folder holding data.csv and data/), or the dataset root containing cam0/.
std::unique_ptr<FrameSource> make_dataset_source(const std::string& folder);
/// Video file through OpenCV; stamps from a timestamps file (one ns per line, or data.csv style
/// "stamp,name"; '#' lines and blank lines ignored; strictly increasing), else time_zero + index / fps (fps
/// from the file, or fallback_fps). Startup errors (SourceError): no such file, a file OpenCV cannot open or
/// whose first frame cannot be decoded, an unreadable or malformed timestamps file, and fewer timestamps than
/// the frames the container declares. At run time read() gives kFailed when the video ends before the frames
/// the container declares or before its timestamps (truncated or corrupt file), or has frames beyond the
/// timestamps file; kEnd only when both end together (or, without timestamps, at the declared end).
std::unique_ptr<FrameSource> make_video_source(const std::string& path, const std::string& timestamps_path,
                                               double fallback_fps, TimeNs time_zero_ns);
/// V4L2 device ("/dev/video0" or an index) through OpenCV CAP_V4L2. exposure <= 0 leaves auto exposure.
/// Frames are stamped now - exposure/2.
std::unique_ptr<FrameSource> make_v4l2_source(const std::string& device, int width, int height, double fps,
                                              double exposure_s);

}  // namespace msl::camera_driver
