#include "msl/scene/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <opencv2/core/utility.hpp>

namespace msl::scene {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

Eigen::Vector3f to_f(const ColorBgr& c) {
  return Eigen::Vector3f(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
}

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Ray / axis-aligned box (slab test): entry distance and the axis of the entry face, or inf.
float ray_box(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& lo,
              const Eigen::Vector3f& hi, int* axis) {
  float t0 = 0.0f, t1 = kInf;
  for (int i = 0; i < 3; ++i) {
    const float inv = 1.0f / d[i];
    float a = (lo[i] - o[i]) * inv, b = (hi[i] - o[i]) * inv;
    if (a > b) std::swap(a, b);
    if (a > t0) {
      t0 = a;
      *axis = i;
    }
    t1 = std::min(t1, b);
    if (t0 > t1) return kInf;
  }
  return t0 > 0.0f ? t0 : kInf;
}

// Audience palette: clothes and seats, never orange.
const Eigen::Vector3f kAudience[] = {{120, 60, 30},   {70, 40, 20},   {90, 90, 90},    {40, 40, 40},
                                     {200, 200, 200}, {160, 120, 80}, {110, 50, 90},   {60, 80, 40},
                                     {140, 140, 60},  {30, 30, 60},   {150, 160, 170}, {90, 110, 130}};

}  // namespace

Renderer::Renderer(const SceneSimulator& sim) : sim_(sim) {
  const auto& cam = sim.camera();
  width_ = cam.intrinsics().width_px;
  height_ = cam.intrinsics().height_px;
  rays_.resize(static_cast<std::size_t>(width_) * height_);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const auto xn = cam.undistort_normalized(Eigen::Vector2d(u, v));
      // Strong distortion far off-axis may not invert: fall back to the pinhole ray.
      const Eigen::Vector2d n = xn ? *xn
                                   : Eigen::Vector2d((u - cam.intrinsics().cx_px) / cam.intrinsics().fx_px,
                                                     (v - cam.intrinsics().cy_px) / cam.intrinsics().fy_px);
      rays_[static_cast<std::size_t>(v) * width_ + u] =
          Eigen::Vector3f(static_cast<float>(n.x()), static_cast<float>(n.y()), 1.0f);
    }
  }
  // Goals: two posts and a crossbar each, white.
  const FieldSpec& f = sim.scenario().field;
  const float hl = static_cast<float>(f.length_m / 2), pt = static_cast<float>(f.post_thickness_m);
  const float gw = static_cast<float>(f.goal_width_m / 2), gh = static_cast<float>(f.goal_height_m);
  const float gd = static_cast<float>(f.goal_depth_m);
  const Eigen::Vector3f white(230, 230, 230), grey(150, 150, 150);
  for (float s : {-1.0f, 1.0f}) {
    const float x0 = s > 0 ? hl : -hl - pt, x1 = s > 0 ? hl + pt : -hl;
    static_boxes_.push_back({{x0, -gw - pt, 0}, {x1, -gw, gh}, white});
    static_boxes_.push_back({{x0, gw, 0}, {x1, gw + pt, gh}, white});
    static_boxes_.push_back({{x0, -gw - pt, gh}, {x1, gw + pt, gh + pt}, white});
    // Back frame of the goal (thin, grey) on the floor and at the back.
    const float bx0 = s > 0 ? hl + gd : -hl - gd - 0.04f, bx1 = bx0 + 0.04f;
    static_boxes_.push_back({{bx0, -gw, 0}, {bx1, gw, 0.04f}, grey});
  }
  // Sub-samples: a g x g grid in the pixel, each with its own slot of the exposure (a Latin-square pairing).
  const int n = sim.scenario().camera.blur_samples;
  const int g = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  int p = 1;
  for (int c : {7, 5, 3, 11, 13, 1}) {
    if (std::gcd(c, n) == 1) {
      p = c;
      break;
    }
  }
  for (int j = 0; j < n; ++j) {
    sample_offset_.emplace_back((static_cast<float>(j % g) + 0.5f) / g - 0.5f,
                                (static_cast<float>((j / g) % g) + 0.5f) / g - 0.5f);
    sample_slot_.push_back((j * p + 3) % n);
  }
}

Eigen::Vector3f Renderer::floor_color(float x, float y) const {
  const FieldSpec& f = sim_.scenario().field;
  const float hl = static_cast<float>(f.length_m / 2), hw = static_cast<float>(f.width_m / 2);
  const float ro = static_cast<float>(f.runoff_m);
  const float ax = std::abs(x), ay = std::abs(y);
  if (ax > hl + ro || ay > hw + ro) return to_f(f.surround_bgr);
  const float lw = static_cast<float>(f.line_width_m / 2);
  const auto near = [lw](float a, float b) { return std::abs(a - b) < lw; };
  bool line = (near(ax, hl) && ay < hw + lw) || (near(ay, hw) && ax < hl + lw) || (ax < lw && ay < hw);
  if (!line) {
    const float r = std::sqrt(x * x + y * y);
    line = near(r, static_cast<float>(f.centre_circle_radius_m)) || r < 0.1f;
  }
  if (!line) {
    for (const auto& [depth, width] : {std::pair<double, double>{f.penalty_depth_m, f.penalty_width_m},
                                       std::pair<double, double>{f.goal_area_depth_m, f.goal_area_width_m}}) {
      const float xd = hl - static_cast<float>(depth), yw = static_cast<float>(width / 2);
      if ((near(ax, xd) && ay < yw + lw) || (near(ay, yw) && ax > xd - lw && ax < hl)) line = true;
    }
  }
  if (line) return to_f(f.line_bgr);
  // Mowing stripes, 2 m wide.
  const bool dark = static_cast<int>(std::floor((x + 100.0f) / 2.0f)) % 2 == 0;
  return to_f(f.grass_bgr) * (dark ? 0.92f : 1.0f);
}

Eigen::Vector3f Renderer::wall_color(int wall, float s, float z) const {
  const FieldSpec& f = sim_.scenario().field;
  const float b = static_cast<float>(f.audience_block_m);
  if (z < 0.8f) {  // advertising boards: dark blue with white stripes
    return std::fmod(std::abs(s), 3.0f) < 0.4f ? Eigen::Vector3f(220, 220, 220)
                                               : Eigen::Vector3f(110, 50, 20);
  }
  const auto i = static_cast<std::int64_t>(std::floor(s / b));
  const auto j = static_cast<std::int64_t>(std::floor((z - 0.8f) / b));
  const std::uint64_t h =
      mix(sim_.scenario().seed * 1315423911ull ^ (static_cast<std::uint64_t>(wall) << 56) ^
          (static_cast<std::uint64_t>(i) << 20) ^ static_cast<std::uint64_t>(j));
  if (f.audience_ball_colour_fraction > 0.0) {
    // A crowd: each cell is one person's shirt with dark seats and aisles around it, so shirts stay apart.
    const float fs = s / b - std::floor(s / b), fz = (z - 0.8f) / b - std::floor((z - 0.8f) / b);
    if (fs < 0.2f || fs > 0.8f || fz > 0.75f) return Eigen::Vector3f(45, 40, 40);
  }
  // Ball-coloured shirts: orange to red, as a detector tuned for the ball sees them.
  if (static_cast<double>((h >> 40) % 10000) < 10000.0 * f.audience_ball_colour_fraction) {
    const float shade = 0.75f + 0.25f * static_cast<float>((h >> 24) % 256) / 255.0f;
    const float green = 40.0f + static_cast<float>((h >> 16) % 80);
    return Eigen::Vector3f(10.0f, green, 250.0f) * shade;
  }
  return kAudience[h % (sizeof(kAudience) / sizeof(kAudience[0]))];
}

void Renderer::render_background(const geometry::Pose3& pose, double t_s, cv::Mat& color,
                                 cv::Mat& depth) const {
  const FieldSpec& f = sim_.scenario().field;
  const Eigen::Matrix3f r = pose.rotation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f o = pose.translation.cast<float>();
  const float xa = static_cast<float>(f.length_m / 2 + f.audience_distance_m);
  const float ya = static_cast<float>(f.width_m / 2 + f.audience_distance_m);
  const float wall_h = static_cast<float>(f.audience_height_m);
  std::vector<Box> boxes = static_boxes_;
  for (const Distractor& d : sim_.scenario().distractors) {
    if (d.shape != Distractor::Shape::kBox) continue;
    const Eigen::Vector3f c = d.centre_at(t_s).cast<float>(), h = (0.5 * d.size_m).cast<float>();
    boxes.push_back({c - h, c + h, to_f(d.color_bgr)});
  }
  const auto same_boxes = [&boxes](const std::vector<Box>& cached) {
    if (cached.size() != boxes.size()) return false;
    for (std::size_t i = 0; i < boxes.size(); ++i)
      if (cached[i].lo != boxes[i].lo || cached[i].hi != boxes[i].hi) return false;
    return true;
  };
  {
    std::lock_guard<std::mutex> lock(background_->mutex);
    const BackgroundCache& c = *background_;
    if (c.valid && c.pose.translation == pose.translation &&
        c.pose.rotation.coeffs() == pose.rotation.coeffs() && same_boxes(c.boxes)) {
      c.color.copyTo(color);
      c.depth.copyTo(depth);
      return;
    }
  }
  const Eigen::Vector3f ceiling = to_f(f.ceiling_bgr);
  // Rows are independent: render them in parallel (same result for any thread count).
  cv::parallel_for_(cv::Range(0, height_), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      auto* out = color.ptr<cv::Vec3f>(v);
      auto* dep = depth.ptr<float>(v);
      for (int u = 0; u < width_; ++u) {
        // Ray parameter t scales the camera-frame ray (x/z, y/z, 1), so t is the camera-frame depth.
        const Eigen::Vector3f d = r * rays_[static_cast<std::size_t>(v) * width_ + u];
        float best = kInf;
        Eigen::Vector3f c = ceiling;
        for (const Box& b : boxes) {
          int axis = 0;
          const float t = ray_box(o, d, b.lo, b.hi, &axis);
          if (t < best) {
            best = t;
            c = b.color * (axis == 2 ? 1.0f : axis == 0 ? 0.85f : 0.7f);
          }
        }
        // Audience walls: the exit of the ray from the stadium box.
        const float tx = d.x() > 0 ? (xa - o.x()) / d.x() : d.x() < 0 ? (-xa - o.x()) / d.x() : kInf;
        const float ty = d.y() > 0 ? (ya - o.y()) / d.y() : d.y() < 0 ? (-ya - o.y()) / d.y() : kInf;
        const float tw = std::min(tx, ty);
        const float tf = d.z() < 0 ? -o.z() / d.z() : kInf;
        if (tf < tw && tf < best) {
          best = tf;
          c = floor_color(o.x() + tf * d.x(), o.y() + tf * d.y());
        } else if (tw < best) {
          const float z = o.z() + tw * d.z();
          if (z >= 0.0f && z < wall_h) {
            best = tw;
            const bool x_wall = tx < ty;
            const int wall = x_wall ? (d.x() > 0 ? 0 : 1) : (d.y() > 0 ? 2 : 3);
            const float s = x_wall ? o.y() + tw * d.y() : o.x() + tw * d.x();
            c = wall_color(wall, s, z) * (x_wall ? 0.9f : 0.8f);
          } else if (z >= wall_h) {
            best = tw + 100.0f;
            c = ceiling;
          }
        }
        out[u] = cv::Vec3f(c.x(), c.y(), c.z());
        dep[u] = best;
      }
    }
  });
  std::lock_guard<std::mutex> lock(background_->mutex);
  BackgroundCache& c = *background_;
  c.valid = true;
  c.pose = pose;
  c.boxes = std::move(boxes);
  color.copyTo(c.color);
  depth.copyTo(c.depth);
}

ImageSphereTruth Renderer::render_sphere(TimeNs t, const std::string& name, bool is_ball, double radius_m,
                                         const Eigen::Vector3f& base, const Eigen::Vector3d& mid_centre,
                                         const std::vector<Eigen::Vector3d>& centres,
                                         const std::vector<geometry::Pose3>& poses, cv::Mat& color_img,
                                         cv::Mat& depth) const {
  const int n = static_cast<int>(centres.size());
  ImageSphereTruth truth;
  truth.name = name;
  truth.is_ball = is_ball;
  // Mid-exposure truth.
  const geometry::Pose3 mid_pose = sim_.camera_pose(t);
  const auto mid = project_sphere(sim_.camera(), mid_pose.inverse().transform(mid_centre), radius_m);
  if (mid) {
    truth.in_front = true;
    truth.projection = *mid;
    const auto& c = mid->outline_centre_px;
    const double rr = mid->outline_radius_px;
    truth.inside_image =
        c.x() - rr >= -0.5 && c.y() - rr >= -0.5 && c.x() + rr <= width_ - 0.5 && c.y() + rr <= height_ - 0.5;
  }
  // Per time slot: centre and light direction in the camera frame, and the screen bounding box.
  std::vector<Eigen::Vector3f> cs(n), light(n);
  std::vector<char> valid(n, 0);
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  const Eigen::Vector3d light_world = Eigen::Vector3d(-0.3, 0.2, 1.0).normalized();
  for (int k = 0; k < n; ++k) {
    const geometry::Pose3 inv = poses[k].inverse();
    const Eigen::Vector3d c = inv.transform(centres[k]);
    const auto p = project_sphere(sim_.camera(), c, radius_m);
    if (!p) continue;
    valid[k] = 1;
    cs[k] = c.cast<float>();
    light[k] = inv.rotate(light_world).cast<float>();
    const double rr = p->outline_radius_px + 2.0;
    u0 = std::min(u0, p->outline_centre_px.x() - rr);
    u1 = std::max(u1, p->outline_centre_px.x() + rr);
    v0 = std::min(v0, p->outline_centre_px.y() - rr);
    v1 = std::max(v1, p->outline_centre_px.y() + rr);
  }
  // A sphere near the camera's side projects to an outline far beyond the image: clamp before the cast.
  const auto to_px = [](double x, int size) { return static_cast<int>(std::clamp(x, -1.0, size + 1.0)); };
  const int iu0 = std::max(0, to_px(std::floor(u0), width_)),
            iu1 = std::min(width_ - 1, to_px(std::ceil(u1), width_));
  const int iv0 = std::max(0, to_px(std::floor(v0), height_)),
            iv1 = std::min(height_ - 1, to_px(std::ceil(v1), height_));
  const float r2 = static_cast<float>(radius_m * radius_m);
  const float inv_r = static_cast<float>(1.0 / radius_m);
  std::size_t visible_hits = 0;
  for (int v = iv0; v <= iv1; ++v) {
    auto* out = color_img.ptr<cv::Vec3f>(v);
    auto* dep = depth.ptr<float>(v);
    for (int u = iu0; u <= iu1; ++u) {
      const std::size_t idx = static_cast<std::size_t>(v) * width_ + u;
      const Eigen::Vector3f ray = rays_[idx];
      // Local ray derivatives from neighbours (the distortion is smooth).
      const Eigen::Vector3f du = u + 1 < width_ ? rays_[idx + 1] - ray : ray - rays_[idx - 1];
      const Eigen::Vector3f dv = v + 1 < height_ ? rays_[idx + width_] - ray : ray - rays_[idx - width_];
      Eigen::Vector3f acc = Eigen::Vector3f::Zero();
      int hits = 0;
      float nearest = kInf;
      for (int j = 0; j < n; ++j) {
        const int k = sample_slot_[j];
        if (!valid[k]) continue;
        const Eigen::Vector3f d = ray + sample_offset_[j].x() * du + sample_offset_[j].y() * dv;
        const float a = d.squaredNorm(), b = d.dot(cs[k]), cc = cs[k].squaredNorm() - r2;
        const float disc = b * b - a * cc;
        if (disc < 0.0f) continue;
        const float th = (b - std::sqrt(disc)) / a;
        if (th <= 0.0f || th >= dep[u]) continue;
        const Eigen::Vector3f normal = (th * d - cs[k]) * inv_r;
        const float shade = 0.55f + 0.45f * std::max(0.0f, normal.dot(light[k]));
        acc += base * shade;
        ++hits;
        nearest = std::min(nearest, th);
      }
      if (!hits) continue;
      visible_hits += static_cast<std::size_t>(hits);
      const cv::Vec3f bg = out[u];
      const float w = static_cast<float>(n - hits);
      out[u] = cv::Vec3f((acc.x() + w * bg[0]) / n, (acc.y() + w * bg[1]) / n, (acc.z() + w * bg[2]) / n);
      if (2 * hits > n) dep[u] = nearest;
    }
  }
  if (truth.in_front) {
    const double area = M_PI * truth.projection.outline_radius_px * truth.projection.outline_radius_px;
    truth.visible_fraction = std::min(1.0, static_cast<double>(visible_hits) / (n * std::max(area, 1e-9)));
  }
  return truth;
}

RenderedFrame Renderer::render(TimeNs t, std::uint64_t noise_key) const {
  const Scenario& sc = sim_.scenario();
  RenderedFrame frame;
  frame.t = t;
  frame.camera_pose = sim_.camera_pose(t);
  cv::Mat color(height_, width_, CV_32FC3), depth(height_, width_, CV_32FC1);
  render_background(frame.camera_pose, to_seconds(t), color, depth);

  // Exposure sub-times: slot k at t - e/2 + (k + 0.5) e / n.
  const int n = sc.camera.blur_samples;
  const double e = sc.camera.exposure_s;
  std::vector<TimeNs> times(n);
  std::vector<geometry::Pose3> poses(n);
  for (int k = 0; k < n; ++k) {
    times[k] = t + from_seconds(-0.5 * e + (k + 0.5) * e / n);
    poses[k] = sim_.camera_pose(times[k]);
  }
  // Far spheres first so near ones cover them.
  struct Item {
    std::string name;
    bool is_ball;
    double radius;
    Eigen::Vector3f color;
    Eigen::Vector3d mid;
    std::vector<Eigen::Vector3d> centres;
    double distance;
  };
  std::vector<Item> items;
  for (int i = 0; i < sim_.ball_count(); ++i) {
    const BallSpec& spec = sim_.ball_spec(i);
    Item ball{i == 0 ? "ball" : "ball" + std::to_string(i),
              true,
              spec.radius_m,
              to_f(spec.color_bgr),
              sim_.ball(t, i).position_m,
              {},
              0.0};
    for (int k = 0; k < n; ++k) ball.centres.push_back(sim_.ball(times[k], i).position_m);
    items.push_back(std::move(ball));
  }
  for (const Distractor& d : sc.distractors) {
    if (d.shape != Distractor::Shape::kSphere) continue;
    Item it{d.name, false, d.radius_m, to_f(d.color_bgr), d.centre_at(to_seconds(t)), {}, 0.0};
    for (int k = 0; k < n; ++k) it.centres.push_back(d.centre_at(to_seconds(times[k])));
    items.push_back(std::move(it));
  }
  for (auto& it : items) it.distance = (it.mid - frame.camera_pose.translation).norm();
  std::vector<std::size_t> order(items.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return items[a].distance > items[b].distance; });
  frame.spheres.resize(items.size());
  for (std::size_t i : order) {
    const Item& it = items[i];
    frame.spheres[i] =
        render_sphere(t, it.name, it.is_ball, it.radius, it.color, it.mid, it.centres, poses, color, depth);
  }
  if (sc.camera.noise_sigma > 0) {
    // In bands of rows, each with its own generator: the noise of one frame was half the renderer's time on
    // one thread; bands keep the image the same whatever the number of threads.
    constexpr int kBandRows = 16;
    const std::uint64_t key = mix(sc.seed * 0x100000001b3ull + noise_key);
    const double sigma = sc.camera.noise_sigma;
    cv::parallel_for_(cv::Range(0, (height_ + kBandRows - 1) / kBandRows), [&](const cv::Range& bands) {
      for (int b = bands.start; b < bands.end; ++b) {
        cv::Mat rows = color.rowRange(b * kBandRows, std::min(height_, (b + 1) * kBandRows));
        cv::Mat noise(rows.size(), CV_32FC3);
        cv::RNG rng(mix(key + static_cast<std::uint64_t>(b) * 0x9e3779b97f4a7c15ull));
        rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
        rows += noise;
      }
    });
  }
  color.convertTo(frame.bgr, CV_8UC3);  // rounds and saturates
  return frame;
}

}  // namespace msl::scene
