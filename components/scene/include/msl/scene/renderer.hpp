// Synthetic camera images by ray casting: floor with MSL lines, goals, audience walls, box distractors (one
// ray per pixel at the exposure mid-point), and spheres (ball, ball-like distractors) with n sub-samples per
// pixel spread over the pixel area and the exposure time, so edges are anti-aliased and motion blur includes
// camera motion. Deterministic: pixel noise is seeded from the scenario seed and a per-frame key.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "msl/common/time.hpp"
#include "msl/scene/scene.hpp"

namespace msl::scene {

/// Image ground truth of one sphere in one frame (at the exposure mid-point).
struct ImageSphereTruth {
  std::string name;  ///< "ball" or the distractor name
  bool is_ball = false;
  bool in_front = false;  ///< projection valid (see project_sphere)
  SphereProjection projection;
  bool inside_image = false;      ///< outline circle entirely inside the image
  double visible_fraction = 0.0;  ///< fraction of the outline disc drawn unoccluded and inside the image
};

/// One rendered frame.
struct RenderedFrame {
  cv::Mat bgr;                            ///< CV_8UC3
  TimeNs t = 0;                           ///< exposure mid-point, relative to scenario time zero
  geometry::Pose3 camera_pose;            ///< T_world_camera at t
  std::vector<ImageSphereTruth> spheres;  ///< the ball first, then sphere distractors
};

/// Renderer bound to a SceneSimulator (which must outlive it).
class Renderer {
 public:
  explicit Renderer(const SceneSimulator& sim);

  /// Renders frame `frame_index` (t = sim.frame_time(frame_index)).
  RenderedFrame render_frame(int frame_index) const {
    return render(sim_.frame_time(frame_index), frame_index);
  }
  /// Renders the image exposed around t; `noise_key` selects the noise pattern (frame index).
  RenderedFrame render(TimeNs t, std::uint64_t noise_key) const;

 private:
  struct Box {
    Eigen::Vector3f lo, hi;
    Eigen::Vector3f color;
  };
  void render_background(const geometry::Pose3& pose, double t_s, cv::Mat& color, cv::Mat& depth) const;
  Eigen::Vector3f floor_color(float x, float y) const;
  Eigen::Vector3f wall_color(int wall, float s, float z) const;
  ImageSphereTruth render_sphere(TimeNs t, const std::string& name, bool is_ball, double radius_m,
                                 const Eigen::Vector3f& color, const Eigen::Vector3d& mid_centre_world,
                                 const std::vector<Eigen::Vector3d>& centres_world,
                                 const std::vector<geometry::Pose3>& poses, cv::Mat& color_img,
                                 cv::Mat& depth) const;

  // The last background with what it was rendered from: a still camera (a goalkeeper waiting) with no
  // moving box gets the same background every frame, most of a frame's rendering time.
  struct BackgroundCache {
    std::mutex mutex;
    bool valid = false;
    geometry::Pose3 pose;
    std::vector<Box> boxes;
    cv::Mat color, depth;
  };

  const SceneSimulator& sim_;
  int width_ = 0, height_ = 0;
  std::unique_ptr<BackgroundCache> background_ = std::make_unique<BackgroundCache>();
  std::vector<Eigen::Vector3f> rays_;           // undistorted (x/z, y/z, 1) per pixel, camera optical frame
  std::vector<Box> static_boxes_;               // goals
  std::vector<int> sample_slot_;                // time slot of each sub-sample
  std::vector<Eigen::Vector2f> sample_offset_;  // pixel offset of each sub-sample
};

}  // namespace msl::scene
