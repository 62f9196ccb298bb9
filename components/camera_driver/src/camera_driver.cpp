#include "msl/camera_driver/camera_driver.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "msl/dataset/dataset.hpp"
#include "msl/robot_description/robot_description.hpp"

namespace msl::camera_driver {

namespace fs = std::filesystem;

namespace {

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\n')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && s[i] == ' ') ++i;
  return s.substr(i);
}

cv::Mat to_bgr(const cv::Mat& img) {
  if (img.type() == CV_8UC3) return img;
  cv::Mat out;
  if (img.channels() == 1) {
    cv::Mat g8;
    img.convertTo(g8, CV_8U, img.depth() == CV_16U ? 1.0 / 256 : 1.0);
    cv::cvtColor(g8, out, cv::COLOR_GRAY2BGR);
  } else if (img.channels() == 4) {
    cv::cvtColor(img, out, cv::COLOR_BGRA2BGR);
  } else {
    img.convertTo(out, CV_8UC3, img.depth() == CV_16U ? 1.0 / 256 : 1.0);
  }
  return out;
}

class DatasetSource : public FrameSource {
 public:
  explicit DatasetSource(const std::string& folder) {
    try {
      entries_ = dataset::read_images(folder);
    } catch (const dataset::DatasetError& e) {
      throw SourceError(std::string("dataset: ") + e.what());
    }
    images_ = dataset::image_folder(folder);
    dir_ = fs::path(images_).parent_path();
    if (fs::exists(dir_ / "sensor.yaml"))
      calibration_ = load_euroc_camera_yaml((dir_ / "sensor.yaml").string());
  }
  ReadResult read(TimeNs, Frame* out) override {
    if (next_ >= entries_.size()) return {ReadStatus::kEnd, "dataset finished"};
    const dataset::ImageEntry& e = entries_[next_++];
    const fs::path p = fs::path(images_) / e.file;
    const cv::Mat img = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
    if (img.empty()) return {ReadStatus::kSkipped, "unreadable or corrupt image " + p.string()};
    out->bgr = to_bgr(img);
    out->stamp = e.stamp;
    out->index = next_ - 1;
    return {ReadStatus::kFrame, ""};
  }
  std::optional<TimeNs> next_stamp() const override {
    if (next_ >= entries_.size()) return std::nullopt;
    return entries_[next_].stamp;
  }
  std::optional<CameraCalibration> calibration() const override { return calibration_; }
  std::string describe() const override {
    return "dataset " + dir_.string() + " (" + std::to_string(entries_.size()) + " images)";
  }

 private:
  fs::path dir_;  // cam0
  std::string images_;
  std::vector<dataset::ImageEntry> entries_;
  std::size_t next_ = 0;
  std::optional<CameraCalibration> calibration_;
};

class VideoSource : public FrameSource {
 public:
  VideoSource(const std::string& path, const std::string& stamps, double fallback_fps, TimeNs t0)
      : path_(path), stamps_path_(stamps), t0_(t0) {
    if (!fs::exists(path)) throw SourceError("video: no such file " + path);
    if (!fs::is_regular_file(path)) throw SourceError("video: not a regular file " + path);
    // FFmpeg only: letting OpenCV probe every backend on a bad file tries GStreamer, image sequences and
    // camera plugins (one enumerates USB devices and leaks), and gives no better answer.
    if (!cap_.open(path, cv::CAP_FFMPEG))
      throw SourceError("video: OpenCV (FFmpeg) cannot open " + path + " (corrupt or unsupported format)");
    fps_ = cap_.get(cv::CAP_PROP_FPS);
    if (!(fps_ > 0 && fps_ < 1000)) fps_ = fallback_fps;
    const double declared = cap_.get(cv::CAP_PROP_FRAME_COUNT);
    if (declared > 0 && declared < 1e9) declared_frames_ = static_cast<std::size_t>(std::llround(declared));
    // The first frame now: a file OpenCV opens but cannot decode is a startup error, not an empty stream.
    if (!cap_.read(pending_) || pending_.empty())
      throw SourceError("video: " + path + " has no readable frame (corrupt or truncated)");
    if (!stamps.empty()) {
      std::ifstream in(stamps);
      if (!in) throw SourceError("video: cannot open timestamps file " + stamps);
      std::string line;
      int n = 0;
      while (std::getline(in, line)) {
        ++n;
        line = trim(line);
        if (line.empty() || line[0] == '#') continue;
        const std::string where = stamps + ":" + std::to_string(n);
        std::size_t used = 0;
        TimeNs t = 0;
        const std::string field = trim(line.substr(0, line.find(',')));
        try {
          t = std::stoll(field, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != field.size())
          throw SourceError("video: " + where + ": bad timestamp '" + line + "' (expected ns)");
        if (!stamps_.empty() && t <= stamps_.back())
          throw SourceError("video: " + where + ": timestamp " + std::to_string(t) +
                            " does not increase (previous " + std::to_string(stamps_.back()) + ")");
        stamps_.push_back(t);
      }
      if (stamps_.empty()) throw SourceError("video: timestamps file " + stamps + " lists no timestamps");
      if (declared_frames_ > 0 && stamps_.size() < declared_frames_) {
        throw SourceError("video: timestamps file " + stamps + " has " + std::to_string(stamps_.size()) +
                          " timestamps but " + path + " has " + std::to_string(declared_frames_) + " frames");
      }
    }
  }
  ReadResult read(TimeNs, Frame* out) override {
    if (failed_) return {ReadStatus::kFailed, failure_};
    cv::Mat img;
    if (!pending_.empty()) {
      img = pending_;
      pending_.release();
    } else if (!cap_.read(img) || img.empty()) {
      return end_of_video();
    }
    if (!stamps_.empty() && index_ >= stamps_.size()) {
      return fail("video: " + path_ + " has more frames than the " + std::to_string(stamps_.size()) +
                  " timestamps in " + stamps_path_);
    }
    out->bgr = to_bgr(img);
    out->stamp = stamp(index_);
    out->index = index_++;
    return {ReadStatus::kFrame, ""};
  }
  std::optional<TimeNs> next_stamp() const override {
    if (failed_ || (!stamps_.empty() && index_ >= stamps_.size())) return std::nullopt;
    return stamp(index_);
  }
  std::string describe() const override {
    std::string d = "video " + path_;
    if (declared_frames_ > 0) d += " (" + std::to_string(declared_frames_) + " frames)";
    if (!stamps_.empty()) d += ", timestamps " + stamps_path_;
    return d;
  }

 private:
  // The decoder has no more frames: the regular end only if that is where the container and the timestamps
  // say the video ends.
  ReadResult end_of_video() {
    const std::string n = std::to_string(index_);
    if (!stamps_.empty() && index_ < stamps_.size()) {
      return fail("video: " + path_ + " ended after " + n + " frames but " + stamps_path_ + " lists " +
                  std::to_string(stamps_.size()) + " timestamps (truncated or corrupt video)");
    }
    if (declared_frames_ > 0 && index_ < declared_frames_) {
      return fail("video: " + path_ + " ended after " + n + " of its " + std::to_string(declared_frames_) +
                  " frames (truncated or corrupt video)");
    }
    return {ReadStatus::kEnd, "video finished after " + n + " frames"};
  }
  ReadResult fail(std::string why) {
    failed_ = true;
    failure_ = std::move(why);
    return {ReadStatus::kFailed, failure_};
  }
  TimeNs stamp(std::size_t i) const {
    return i < stamps_.size() ? stamps_[i] : t0_ + from_seconds(static_cast<double>(i) / fps_);
  }
  std::string path_, stamps_path_;
  cv::VideoCapture cap_;
  cv::Mat pending_;
  double fps_ = 30.0;
  TimeNs t0_ = 0;
  std::size_t declared_frames_ = 0;
  std::vector<TimeNs> stamps_;
  std::size_t index_ = 0;
  bool failed_ = false;
  std::string failure_;
};

class V4l2Source : public FrameSource {
 public:
  V4l2Source(std::string device, int w, int h, double fps, double exposure)
      : device_(std::move(device)), w_(w), h_(h), fps_(fps), exposure_(exposure) {
    if (!open()) throw SourceError("v4l2: cannot open camera " + device_);
  }
  ReadResult read(TimeNs now, Frame* out) override {
    cv::Mat img;
    if (!cap_.isOpened() || !cap_.read(img) || img.empty()) {
      cap_.release();
      return {ReadStatus::kDisconnected, "camera " + device_ + " stopped delivering frames"};
    }
    out->bgr = to_bgr(img);
    out->stamp = now - from_seconds(0.5 * std::max(0.0, exposure_));
    out->index = index_++;
    return {ReadStatus::kFrame, ""};
  }
  bool reopen() override { return open(); }
  std::string describe() const override { return "v4l2 " + device_; }

 private:
  bool open() {
    const bool is_index = !device_.empty() && device_.find_first_not_of("0123456789") == std::string::npos;
    if (!is_index && !fs::exists(device_)) return false;
    const bool ok = is_index ? cap_.open(std::stoi(device_), cv::CAP_V4L2) : cap_.open(device_, cv::CAP_V4L2);
    if (!ok) return false;
    cap_.set(cv::CAP_PROP_FRAME_WIDTH, w_);
    cap_.set(cv::CAP_PROP_FRAME_HEIGHT, h_);
    cap_.set(cv::CAP_PROP_FPS, fps_);
    if (exposure_ > 0) {
      cap_.set(cv::CAP_PROP_AUTO_EXPOSURE, 1);           // V4L2 manual mode
      cap_.set(cv::CAP_PROP_EXPOSURE, exposure_ * 1e4);  // V4L2 units of 100 us
    }
    return true;
  }
  std::string device_;
  int w_, h_;
  double fps_, exposure_;
  cv::VideoCapture cap_;
  std::uint64_t index_ = 0;
};

}  // namespace

namespace {
CameraCalibration opencv_yaml_calibration(const std::string& path, std::string text);
CameraCalibration opencv_xml_calibration(const std::string& path);
}  // namespace

CameraCalibration load_opencv_calibration(const std::string& path) {
  if (!fs::exists(path)) throw SourceError("calibration: no such file " + path);
  // OpenCV 4.6's XML parser dereferences null on a NUL byte in the declaration (found by fuzz_camera_info):
  // a calibration is text, and small.
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec || size > (1u << 20))
    throw SourceError("calibration: " + path + ": not a calibration file (over 1 MB)");
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.find('\0') != std::string::npos)
    throw SourceError("calibration: " + path + ": not a text file (NUL byte at " +
                      std::to_string(text.find('\0')) + ")");
  CameraCalibration c;
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || text[first] != '<') {
    // YAML with yaml-cpp: OpenCV 4.6's own parser looped forever on a 136-byte file (fuzz_camera_info).
    c = opencv_yaml_calibration(path, text);
  } else {
    c = opencv_xml_calibration(path);
  }
  if (c.width <= 0 || c.height <= 0 || !(c.fx > 0) || !(c.fy > 0)) {
    throw SourceError("calibration: " + path + ": image size and focal lengths must be positive");
  }
  bool finite = std::isfinite(c.fx) && std::isfinite(c.fy) && std::isfinite(c.cx) && std::isfinite(c.cy);
  for (const double v : c.distortion) finite = finite && std::isfinite(v);
  if (!finite)
    throw SourceError("calibration: " + path + ": camera_matrix or distortion_coefficients not finite");
  return c;
}

namespace {

// camera_calibration's YAML: "%YAML:1.0" (OpenCV's form of the directive, which yaml-cpp does not take),
// then image_width, image_height and "!!opencv-matrix" maps {rows, cols, dt, data}.
CameraCalibration opencv_yaml_calibration(const std::string& path, std::string text) {
  if (text.rfind("%YAML", 0) == 0) text.erase(0, std::min(text.find('\n'), text.size()));
  const auto fail = [&path](const std::string& why) -> SourceError {
    return SourceError("calibration: " + path + ": " + why);
  };
  CameraCalibration c;
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) throw fail("not a YAML map of calibration keys");
    const auto matrix = [&](const char* key, std::size_t min_size, std::size_t max_size) {
      std::vector<double> v;
      const YAML::Node n = root[key];
      if (!n) return v;
      const YAML::Node rows = n["rows"], cols = n["cols"], data = n["data"];
      if (!n.IsMap() || !rows || !cols || !data || !data.IsSequence())
        throw fail(std::string(key) + " is not an opencv-matrix (rows, cols, data)");
      const long r = rows.as<long>(), k = cols.as<long>();
      if (r <= 0 || k <= 0 || r > 16 || k > 16 || static_cast<std::size_t>(r * k) != data.size() ||
          data.size() < min_size || data.size() > max_size)
        throw fail(std::string(key) + ": rows x cols must equal the data's " + std::to_string(data.size()) +
                   " values (" + std::to_string(min_size) + " to " + std::to_string(max_size) + ")");
      for (const auto& x : data) v.push_back(x.as<double>());
      return v;
    };
    const std::vector<double> k = matrix("camera_matrix", 9, 9);
    if (k.empty()) throw fail("no camera_matrix");
    const std::vector<double> d = matrix("distortion_coefficients", 1, 16);
    if (!root["image_width"] || !root["image_height"]) throw fail("no image_width / image_height");
    c.width = root["image_width"].as<int>();
    c.height = root["image_height"].as<int>();
    c.fx = k[0];
    c.fy = k[4];
    c.cx = k[2];
    c.cy = k[5];
    c.distortion.assign(5, 0.0);
    for (std::size_t i = 0; i < std::min<std::size_t>(5, d.size()); ++i) c.distortion[i] = d[i];
  } catch (const YAML::Exception& e) {
    throw fail("cannot parse: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
  return c;
}

CameraCalibration opencv_xml_calibration(const std::string& path) {
  // OpenCV throws from open() and from every read of a node of the wrong kind.
  CameraCalibration c;
  try {
    cv::FileStorage fsf(path, cv::FileStorage::READ);
    if (!fsf.isOpened()) throw SourceError("calibration: cannot open " + path);
    // OpenCV sizes a matrix from its rows/cols keys before it reads the data: a file whose keys are wrong
    // asked for gigabytes (found by fuzz_camera_info). Small matrices only.
    const auto small_matrix = [&](const char* key, int max_elements) {
      const cv::FileNode n = fsf[key];
      if (n.empty()) return true;
      const cv::FileNode rows = n["rows"], cols = n["cols"], data = n["data"];
      const bool ok = n.isMap() && rows.isInt() && cols.isInt() && data.isSeq() &&
                      static_cast<int>(rows) > 0 && static_cast<int>(cols) > 0 &&
                      static_cast<long>(static_cast<int>(rows)) * static_cast<int>(cols) <= max_elements &&
                      static_cast<long>(data.size()) ==
                          static_cast<long>(static_cast<int>(rows)) * static_cast<int>(cols);
      if (!ok)
        throw SourceError("calibration: " + path + ": " + key +
                          " is not a small opencv-matrix (rows, cols, data)");
      return true;
    };
    small_matrix("camera_matrix", 9);
    small_matrix("distortion_coefficients", 16);
    cv::Mat k, d;
    fsf["camera_matrix"] >> k;
    fsf["distortion_coefficients"] >> d;
    if (k.rows != 3 || k.cols != 3 || k.channels() != 1)
      throw SourceError("calibration: " + path + ": camera_matrix must be 3x3");
    fsf["image_width"] >> c.width;
    fsf["image_height"] >> c.height;
    k.convertTo(k, CV_64F);
    c.fx = k.at<double>(0, 0);
    c.fy = k.at<double>(1, 1);
    c.cx = k.at<double>(0, 2);
    c.cy = k.at<double>(1, 2);
    c.distortion.assign(5, 0.0);
    if (!d.empty()) {
      d.convertTo(d, CV_64F);
      const int n = std::min<int>(5, static_cast<int>(d.total() * d.channels()));
      for (int i = 0; i < n; ++i) c.distortion[i] = d.ptr<double>()[i];
    }
  } catch (const SourceError&) {
    throw;
  } catch (const std::exception& e) {  // cv::Exception, and std::length_error from OpenCV's parsers
    throw SourceError("calibration: cannot parse " + path + ": " + e.what());
  }
  return c;
}

}  // namespace

CameraCalibration calibration_of(const robot_description::Camera& cam) {
  CameraCalibration c;
  c.width = cam.width_px;
  c.height = cam.height_px;
  c.fx = cam.intrinsics[0];
  c.fy = cam.intrinsics[1];
  c.cx = cam.intrinsics[2];
  c.cy = cam.intrinsics[3];
  c.distortion.assign(cam.distortion.begin(), cam.distortion.end());
  return c;
}

CameraCalibration load_euroc_camera_yaml(const std::string& path) {
  try {
    return calibration_of(robot_description::read_camera_sensor_yaml(path));
  } catch (const robot_description::DescriptionError& e) {
    throw SourceError(std::string("calibration: ") + e.what());
  }
}

std::unique_ptr<FrameSource> make_dataset_source(const std::string& folder) {
  return std::make_unique<DatasetSource>(folder);
}
std::unique_ptr<FrameSource> make_video_source(const std::string& path, const std::string& timestamps_path,
                                               double fallback_fps, TimeNs time_zero_ns) {
  return std::make_unique<VideoSource>(path, timestamps_path, fallback_fps, time_zero_ns);
}
std::unique_ptr<FrameSource> make_v4l2_source(const std::string& device, int width, int height, double fps,
                                              double exposure_s) {
  return std::make_unique<V4l2Source>(device, width, height, fps, exposure_s);
}

}  // namespace msl::camera_driver
