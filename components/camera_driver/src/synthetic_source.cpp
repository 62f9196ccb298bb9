#include "msl/camera_driver/synthetic_source.hpp"

#include "msl/scene/renderer.hpp"

namespace msl::camera_driver {

namespace {

class SyntheticSource : public FrameSource {
 public:
  SyntheticSource(const std::string& path, TimeNs t0, std::size_t prerender_max_bytes,
                  const std::function<bool()>& cancelled, std::optional<TimeNs> start)
      : sim_(std::make_unique<scene::SceneSimulator>(load(path))), renderer_(*sim_), t0_(t0), path_(path) {
    if (start && *start > t0_) {
      while (k_ < sim_->frame_count() && t0_ + sim_->recorded_stamp(k_) <= *start) ++k_;
      return;
    }
    const auto& c = sim_->scenario().camera.intrinsics;
    const std::size_t bytes = static_cast<std::size_t>(sim_->frame_count()) * 3u *
                              static_cast<std::size_t>(c.width_px) * static_cast<std::size_t>(c.height_px);
    if (bytes > 0 && bytes <= prerender_max_bytes) {
      frames_.reserve(static_cast<std::size_t>(sim_->frame_count()));
      for (int k = 0; k < sim_->frame_count(); ++k) {
        if (cancelled && cancelled()) throw Cancelled();
        frames_.push_back(renderer_.render_frame(k).bgr);
      }
    }
  }
  ReadResult read(TimeNs, Frame* out) override {
    while (k_ < sim_->frame_count() && sim_->frame_dropped(k_)) ++k_;  // the camera never delivers these
    if (k_ >= sim_->frame_count()) return {ReadStatus::kEnd, "scenario finished"};
    if (static_cast<std::size_t>(k_) < frames_.size()) {
      out->bgr = std::move(frames_[static_cast<std::size_t>(k_)]);
    } else {
      out->bgr = renderer_.render_frame(k_).bgr;
    }
    out->stamp = t0_ + sim_->recorded_stamp(k_);
    out->index = static_cast<std::uint64_t>(k_++);
    return {ReadStatus::kFrame, ""};
  }

  std::optional<TimeNs> next_stamp() const override {
    int k = k_;
    while (k < sim_->frame_count() && sim_->frame_dropped(k)) ++k;
    if (k >= sim_->frame_count()) return std::nullopt;
    return t0_ + sim_->recorded_stamp(k);
  }
  void skip() override {
    while (k_ < sim_->frame_count() && sim_->frame_dropped(k_)) ++k_;
    ++k_;
  }
  std::optional<CameraCalibration> calibration() const override {
    const auto& c = sim_->scenario().camera;
    CameraCalibration cal;
    cal.width = c.intrinsics.width_px;
    cal.height = c.intrinsics.height_px;
    cal.fx = c.intrinsics.fx_px;
    cal.fy = c.intrinsics.fy_px;
    cal.cx = c.intrinsics.cx_px;
    cal.cy = c.intrinsics.cy_px;
    cal.distortion = {c.distortion.k1, c.distortion.k2, c.distortion.p1, c.distortion.p2, c.distortion.k3};
    return cal;
  }
  std::string describe() const override { return "synthetic " + path_; }

 private:
  static scene::Scenario load(const std::string& path) {
    try {
      return scene::load_scenario(path);
    } catch (const scene::ScenarioError& e) {
      throw SourceError(std::string("synthetic: ") + e.what());
    }
  }
  std::unique_ptr<scene::SceneSimulator> sim_;
  scene::Renderer renderer_;
  TimeNs t0_;
  std::string path_;
  std::vector<cv::Mat> frames_;  // the whole scenario, when rendered at start
  int k_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> make_synthetic_source(const std::string& scenario_path, TimeNs time_zero_ns,
                                                   std::size_t prerender_max_bytes,
                                                   const std::function<bool()>& cancelled,
                                                   std::optional<TimeNs> start_ns) {
  return std::make_unique<SyntheticSource>(scenario_path, time_zero_ns, prerender_max_bytes, cancelled,
                                           start_ns);
}

}  // namespace msl::camera_driver
