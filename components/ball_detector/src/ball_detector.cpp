#include "msl/ball_detector/ball_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

namespace msl::ball_detector {

namespace {

using geometry::tangent_basis;

struct EdgePoint {
  double x, y, w;
};

struct Circle {
  double cx = 0, cy = 0, r = 0;
  bool ok = false;
};

// Bilinear BGR sample; false outside the image.
inline bool sample_bgr(const cv::Mat& img, double x, double y, float* out) {
  if (x < 0.0 || y < 0.0 || x > img.cols - 1.001 || y > img.rows - 1.001) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  const std::uint8_t* a = img.ptr<std::uint8_t>(y0) + 3 * x0;
  const std::uint8_t* b = img.ptr<std::uint8_t>(y0 + 1) + 3 * x0;
  for (int c = 0; c < 3; ++c) {
    const double top = a[c] + fx * (a[c + 3] - a[c]);
    const double bot = b[c] + fx * (b[c + 3] - b[c]);
    out[c] = static_cast<float>(top + fy * (bot - top));
  }
  return true;
}

// Circle through three points (perpendicular bisectors).
Circle circle_from_3(const EdgePoint& a, const EdgePoint& b, const EdgePoint& c) {
  const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  const double d = 2.0 * (bx * cy - by * cx);
  Circle out;
  if (std::abs(d) < 1e-9) return out;
  const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  const double ux = (cy * b2 - by * c2) / d, uy = (bx * c2 - cx * b2) / d;
  out.cx = a.x + ux;
  out.cy = a.y + uy;
  out.r = std::sqrt(ux * ux + uy * uy);
  out.ok = std::isfinite(out.r);
  return out;
}

// Weighted algebraic (Kasa) circle fit: u^2 + v^2 = 2 a u + 2 b v + c.
Circle kasa_fit(const std::vector<EdgePoint>& pts) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector3d row(2 * p.x, 2 * p.y, 1.0);
    ata += p.w * row * row.transpose();
    atb += p.w * row * (p.x * p.x + p.y * p.y);
  }
  Circle out;
  const Eigen::Vector3d s = ata.ldlt().solve(atb);
  if (!s.allFinite()) return out;
  out.cx = s(0);
  out.cy = s(1);
  const double r2 = s(2) + s(0) * s(0) + s(1) * s(1);
  if (r2 <= 0) return out;
  out.r = std::sqrt(r2);
  out.ok = true;
  return out;
}

double clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

// Result of the iteratively reweighted geometric circle fit.
struct CircleFit {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();         ///< centre u, v and radius
  Eigen::Matrix3d hess = Eigen::Matrix3d::Identity();  ///< J^T W J with weights normalised to mean 1
  double s2 = 0.0;                                     ///< per-point residual variance
  int inliers = 0;
  bool ok = false;
};

// IRLS geometric circle fit from x0. Two rounds: the RANSAC bound tau, then a bound from the residual scale
// of the first round, which drops edge points of an occluder close to the circle (chord ends). Not ok if
// fewer than 6 points support it or the step is not finite.
CircleFit irls_circle_fit(const std::vector<EdgePoint>& pts, const Eigen::Vector3d& x0, double tau) {
  CircleFit f;
  f.x = x0;
  double bound = tau;
  for (int it = 0; it < 16; ++it) {
    if (it == 8) bound = std::clamp(4.0 * std::sqrt(f.s2), 0.5, tau);
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jte = Eigen::Vector3d::Zero();
    double wsum = 0, we2 = 0;
    int inliers = 0;
    for (const auto& e : pts) {
      const double ddx = e.x - f.x(0), ddy = e.y - f.x(1);
      const double d = std::hypot(ddx, ddy);
      const double res = d - f.x(2);
      if (std::abs(res) >= bound || d < 1e-9) continue;
      const Eigen::Vector3d jrow(-ddx / d, -ddy / d, -1.0);
      jtj += e.w * jrow * jrow.transpose();
      jte += e.w * jrow * res;
      wsum += e.w;
      we2 += e.w * res * res;
      ++inliers;
    }
    f.inliers = inliers;
    if (inliers < 6) return f;
    const Eigen::Vector3d dx = jtj.ldlt().solve(-jte);
    if (!dx.allFinite()) return f;
    f.x += dx;
    // Weights normalised to mean 1, so s2 is the per-point residual variance.
    const double mean_w = wsum / inliers;
    f.hess = jtj / mean_w;
    f.s2 = we2 / wsum * inliers / std::max(1, inliers - 3);
    if (dx.norm() < 1e-4 && it >= 8) break;
    if (dx.norm() < 1e-4) it = 7;
  }
  f.ok = true;
  return f;
}

struct ConeFit {
  ImageCircle circle;                                 ///< outline circle of the fitted cone [px]
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity();  ///< of circle u, v, radius [px^2]
  double s2 = 0.0;                                    ///< residual variance in the virtual view [px^2]
  int inliers = 0;
  bool ok = false;
};

// The cone through the edge points' rays: each view is a virtual pinhole camera looking along the current
// axis estimate, with the focal length that gives it the image's local scale (so thresholds and residuals
// stay in pixels); the cone's outline is a circle there, fitted by IRLS, and its centre moves the axis. x_img
// is the image circle fit (start).
ConeFit fit_cone(const geometry::PinholeCamera& cam, const std::vector<EdgePoint>& pts,
                 const Eigen::Vector3d& x_img, double tau, const DetectorParams& p) {
  ConeFit out;
  std::vector<Eigen::Vector3d> rays;
  std::vector<double> w;
  rays.reserve(pts.size());
  w.reserve(pts.size());
  for (const auto& e : pts) {
    if (const auto r = cam.pixel_to_ray(Eigen::Vector2d(e.x, e.y))) {
      rays.push_back(*r);
      w.push_back(e.w);
    }
  }
  if (rays.size() < 6) return out;
  const auto a0 = cam.pixel_to_ray(Eigen::Vector2d(x_img(0), x_img(1)));
  if (!a0) return out;
  Eigen::Vector3d a = *a0, e1, e2;
  tangent_basis(a, &e1, &e2);
  // Image pixels per unit of the tangent plane at the ball (projection and distortion Jacobian).
  constexpr double kEps = 1e-3;
  const auto pu1 = cam.project(a + kEps * e1, 1e-3), pu0 = cam.project(a - kEps * e1, 1e-3);
  const auto pv1 = cam.project(a + kEps * e2, 1e-3), pv0 = cam.project(a - kEps * e2, 1e-3);
  if (!pu1 || !pu0 || !pv1 || !pv0) return out;
  Eigen::Matrix2d jac;
  jac.col(0) = (*pu1 - *pu0) / (2 * kEps);
  jac.col(1) = (*pv1 - *pv0) / (2 * kEps);
  const double fv = std::sqrt(std::abs(jac.determinant()));
  if (!(fv > 1e-6) || !std::isfinite(fv)) return out;

  std::vector<EdgePoint> view;
  view.reserve(rays.size());
  Eigen::Vector3d x(0, 0, x_img(2));
  CircleFit fit;
  for (int k = 0; k < std::max(1, p.cone_fit_views); ++k) {
    tangent_basis(a, &e1, &e2);
    view.clear();
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const double z = rays[i].dot(a);
      if (z < 0.2) continue;  // beyond 78 degrees from the axis: not this ball's outline
      view.push_back({fv * rays[i].dot(e1) / z, fv * rays[i].dot(e2) / z, w[i]});
    }
    fit = irls_circle_fit(view, Eigen::Vector3d(0, 0, x(2)), tau);
    if (!fit.ok || !(fit.x(2) > 0)) return out;
    x = fit.x;
    a = (a + (x(0) / fv) * e1 + (x(1) / fv) * e2).normalized();
    if (std::hypot(x(0), x(1)) < 1e-3) break;
  }
  const double half_angle = std::atan(x(2) / fv);
  const int n = std::max(8, p.outline_points);
  const auto c0 = cone_outline_circle(cam, a, half_angle, n);
  if (!c0) return out;
  // Covariance: the virtual fit's (centre offset, radius) carried into the image circle by finite
  // differences.
  tangent_basis(a, &e1, &e2);
  constexpr double kStep = 0.01;  // virtual px
  Eigen::Matrix3d jc;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d ak = a;
    double hk = half_angle;
    if (k == 0) ak = (a + (kStep / fv) * e1).normalized();
    if (k == 1) ak = (a + (kStep / fv) * e2).normalized();
    if (k == 2) hk = std::atan((x(2) + kStep) / fv);
    const auto ck = cone_outline_circle(cam, ak, hk, n);
    if (!ck) return out;
    jc.col(k) = Eigen::Vector3d(ck->u - c0->u, ck->v - c0->v, ck->radius - c0->radius) / kStep;
  }
  const Eigen::Matrix3d cov_v = fit.s2 * fit.hess.inverse();
  out.cov = jc * cov_v * jc.transpose();
  if (!out.cov.allFinite()) return out;
  out.circle = *c0;
  out.s2 = fit.s2;
  out.inliers = fit.inliers;
  out.ok = true;
  return out;
}

}  // namespace

const char* to_string(ImageStatus s) {
  switch (s) {
    case ImageStatus::kOk:
      return "ok";
    case ImageStatus::kEmpty:
      return "empty";
    case ImageStatus::kWrongType:
      return "wrong_type";
    case ImageStatus::kWrongEncoding:
      return "wrong_encoding";
    case ImageStatus::kTruncated:
      return "truncated";
  }
  return "?";
}

BallDetector::BallDetector(const DetectorParams& params, const geometry::PinholeCamera& camera)
    : BallDetector(params) {
  camera_ = camera;
}

BallDetector::BallDetector(const DetectorParams& params) : params_(params) {
  if (params_.open_kernel_px > 1) {
    open_kernel_ =
        cv::getStructuringElement(cv::MORPH_ELLIPSE, {params_.open_kernel_px, params_.open_kernel_px});
  }
  if (params_.close_kernel_px > 1) {
    close_kernel_ =
        cv::getStructuringElement(cv::MORPH_ELLIPSE, {params_.close_kernel_px, params_.close_kernel_px});
  }
}

DetectionResult BallDetector::detect(const cv::Mat& bgr) {
  DetectionResult result;
  auto& diag = result.diagnostics;
  if (bgr.empty() || bgr.cols < 3 || bgr.rows < 3) {
    diag.status = ImageStatus::kEmpty;
    return result;
  }
  if (bgr.type() != CV_8UC3) {
    diag.status = ImageStatus::kWrongType;
    return result;
  }
  bool calibrated = false;
  if (camera_ && params_.calibrated_fit) {
    calibrated = camera_->intrinsics().width_px == bgr.cols && camera_->intrinsics().height_px == bgr.rows;
    diag.camera_mismatch = !calibrated;
  }
  diag.calibrated = calibrated;
  // 1. Colour segmentation in HSV.
  cv::cvtColor(bgr, hsv_, cv::COLOR_BGR2HSV);
  const HsvRange& h = params_.hsv;
  if (h.h_min <= h.h_max) {
    cv::inRange(hsv_, cv::Scalar(h.h_min, h.s_min, h.v_min), cv::Scalar(h.h_max, h.s_max, h.v_max), mask_);
  } else {
    cv::inRange(hsv_, cv::Scalar(h.h_min, h.s_min, h.v_min), cv::Scalar(179, h.s_max, h.v_max), mask_);
    cv::inRange(hsv_, cv::Scalar(0, h.s_min, h.v_min), cv::Scalar(h.h_max, h.s_max, h.v_max), tmp_);
    mask_ |= tmp_;
  }
  // 2. Morphology: opening removes speckle, closing fills highlights.
  if (!open_kernel_.empty()) cv::morphologyEx(mask_, mask_, cv::MORPH_OPEN, open_kernel_);
  if (!close_kernel_.empty()) cv::morphologyEx(mask_, mask_, cv::MORPH_CLOSE, close_kernel_);
  // 3. Blobs: outer contours (cheaper than labelling the whole image for a sparse mask), each filled into its
  // own padded region of interest (filling also closes holes such as highlights).
  contours_.clear();
  cv::findContours(mask_, contours_, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  diag.blobs = static_cast<int>(contours_.size());
  std::vector<Candidate> all;
  for (std::size_t i = 0; i < contours_.size(); ++i) {
    const cv::Rect bbox = cv::boundingRect(contours_[i]);
    if (bbox.area() < params_.min_area_px) {
      ++diag.rejected_size;
      continue;
    }
    const int pad = std::max(4, static_cast<int>(0.6 * std::max(bbox.width, bbox.height)));
    const cv::Rect roi =
        (bbox + cv::Size(2 * pad, 2 * pad) - cv::Point(pad, pad)) & cv::Rect(0, 0, bgr.cols, bgr.rows);
    blob_.create(roi.size(), CV_8UC1);
    blob_.setTo(0);
    cv::drawContours(blob_, contours_, static_cast<int>(i), cv::Scalar(255), cv::FILLED, cv::LINE_8,
                     cv::noArray(), 0, -roi.tl());
    const cv::Moments mo = cv::moments(blob_, true);
    const double area = mo.m00;
    if (area < params_.min_area_px || area > params_.max_area_px) {
      ++diag.rejected_size;
      continue;
    }
    Candidate c;
    c.area = area;
    c.bbox = bbox;
    c.centroid_u = roi.x + mo.m10 / mo.m00;
    c.centroid_v = roi.y + mo.m01 / mo.m00;
    c.perimeter = cv::arcLength(contours_[i], true);
    if (!refine(bgr, roi, blob_, calibrated, &c, &diag)) {
      ++diag.rejected_fit;
      continue;
    }
    if (c.score < params_.min_score) {
      ++diag.rejected_score;
      continue;
    }
    all.push_back(c);
  }
  std::sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  if (static_cast<int>(all.size()) > params_.max_candidates) {
    diag.rejected_score += static_cast<int>(all.size()) - params_.max_candidates;
    all.resize(static_cast<std::size_t>(params_.max_candidates));
  }
  result.candidates = std::move(all);
  return result;
}

bool BallDetector::refine(const cv::Mat& bgr, const cv::Rect& roi, const cv::Mat& blob, bool calibrated,
                          Candidate* c, DetectionDiagnostics* diag) {
  const DetectorParams& p = params_;
  // Contour perimeter counts pixel steps, so a disc's circularity is a bit below 1.
  c->circularity = c->perimeter > 0 ? clamp01(4.0 * M_PI * c->area / (c->perimeter * c->perimeter)) : 0.0;

  cv::Mat inner_mask, ring_mask;
  cv::erode(blob, inner_mask, cv::Mat());
  if (cv::countNonZero(inner_mask) < 3) inner_mask = blob;
  cv::dilate(blob, ring_mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7}));
  cv::dilate(blob, tmp_, cv::Mat());
  ring_mask.setTo(0, tmp_);
  const cv::Scalar inner = cv::mean(bgr(roi), inner_mask);
  const cv::Scalar ring =
      cv::countNonZero(ring_mask) > 0 ? cv::mean(bgr(roi), ring_mask) : cv::Scalar(0, 0, 0);
  // Blob-vs-surrounding contrast: the scale of the per-ray edge contrasts.
  double n2 = 0;
  for (int i = 0; i < 3; ++i) n2 += (inner[i] - ring[i]) * (inner[i] - ring[i]);

  const double r_area = std::sqrt(c->area / M_PI);
  const double r0 = std::max(r_area, 0.5 * std::max(c->bbox.width, c->bbox.height));
  // Blob-only estimate, used when the edges do not support a fit.
  const auto fallback = [&]() {
    c->u = c->centroid_u;
    c->v = c->centroid_v;
    c->radius = r_area;
    c->centre_sigma = std::max(0.5, 0.3 * r_area);
    c->radius_sigma = std::max(0.5, 0.3 * r_area);
    c->fill_ratio = 1.0;
    c->fitted = false;
    c->score = 0.25 * (0.5 + 0.5 * c->circularity);
    return r_area >= p.min_radius_px && r_area <= p.max_radius_px;
  };
  if (n2 < 400.0) return fallback();  // under 20 levels of contrast: no reliable edge

  // 4. Sub-pixel edge points along rays. The blob mask says where each ray leaves the blob; around that exit
  // the colour profile is projected on the ray's own inner-minus-outer colour (a ball against a white post on
  // one side and dark audience on the other has no single good colour axis) and the edge is where it crosses
  // half way between its inner and outer values.
  const int rays = std::clamp(static_cast<int>(std::lround(2.0 * M_PI * r0)), 24, 128);
  const double step = 0.25;
  const double s0 = p.edge_search_inner * r0, s1 = p.edge_search_outer * r0 + 3.0;
  const int samples = static_cast<int>((s1 - s0) / step) + 1;
  const int half = 8;  // 2 px at 0.25 px steps
  const double global_contrast = std::sqrt(n2);
  std::vector<float> col(3 * static_cast<std::size_t>(samples)), prof(static_cast<std::size_t>(samples));
  std::vector<EdgePoint> pts;
  pts.reserve(static_cast<std::size_t>(rays));
  for (int i = 0; i < rays; ++i) {
    const double th = 2.0 * M_PI * i / rays;
    const double dx = std::cos(th), dy = std::sin(th);
    // Sample outwards; stop `half` samples after the first inside -> outside crossing of the mask.
    int m = 0, stop = samples, k = -1, j = -1;
    for (; m < stop; ++m) {
      const double s = s0 + m * step, x = c->centroid_u + s * dx, y = c->centroid_v + s * dy;
      if (!sample_bgr(bgr, x, y, &col[3 * static_cast<std::size_t>(m)])) break;
      const int mx = static_cast<int>(std::lround(x)) - roi.x, my = static_cast<int>(std::lround(y)) - roi.y;
      const bool in = mx >= 0 && my >= 0 && mx < blob.cols && my < blob.rows && blob.at<std::uint8_t>(my, mx);
      if (in) {
        if (k < 0) k = m;
      } else if (k >= 0 && j < 0) {
        j = m;
        stop = std::min(samples, m + half + 1);
      }
    }
    if (j < 0 || m <= j) continue;  // no exit before the image border or the search end
    const int a = std::max(k, j - half), b = std::min(m - 1, j + half);
    if (b - a < 4) continue;
    // Local inner and outer colours: mean of the two samples at each end of the window.
    double lin[3], lout[3], lax[3], ln2 = 0;
    for (int ch = 0; ch < 3; ++ch) {
      lin[ch] = 0.5 * (col[3 * a + ch] + col[3 * (a + 1) + ch]);
      lout[ch] = 0.5 * (col[3 * b + ch] + col[3 * (b - 1) + ch]);
      lax[ch] = lin[ch] - lout[ch];
      ln2 += lax[ch] * lax[ch];
    }
    const double contrast = std::sqrt(ln2) / global_contrast;
    if (contrast < p.min_edge_contrast || ln2 < 1e-6) continue;
    for (int q = a; q <= b; ++q) {
      double acc = 0;
      for (int ch = 0; ch < 3; ++ch) acc += (col[3 * q + ch] - lout[ch]) * lax[ch];
      prof[q] = static_cast<float>(acc / ln2);
    }
    const float thr = static_cast<float>(0.5 * (prof[a] + prof[b]));
    int q = a + 1;
    while (q <= b && prof[q] >= thr) ++q;
    if (q > b) continue;
    const double s = s0 + step * ((q - 1) + (prof[q - 1] - thr) / std::max(1e-6f, prof[q - 1] - prof[q]));
    // Weight by contrast, capped: a bright occluder edge must not outweigh the ball's own outline.
    pts.push_back({c->centroid_u + s * dx, c->centroid_v + s * dy, std::min(contrast, 1.0)});
  }
  c->edge_points = static_cast<int>(pts.size());
  if (pts.size() < 6) return fallback();

  // 5. RANSAC for the inlier set (partial occlusion, touching objects), then IRLS geometric circle fit.
  const double tau = std::max(p.inlier_threshold_px, p.inlier_threshold_frac * r0);
  // MSAC support: inliers count by how well they fit, so a tight arc beats a loose arc-plus-chord.
  const auto support = [&](const Circle& h) {
    double s = 0;
    for (const auto& e : pts) {
      const double res = std::hypot(e.x - h.cx, e.y - h.cy) - h.r;
      s += e.w * std::max(0.0, tau * tau - res * res);
    }
    return s;
  };
  Circle best = kasa_fit(pts);
  double best_support = best.ok ? support(best) : -1.0;
  std::uint32_t lcg = 12345u + static_cast<std::uint32_t>(pts.size());
  const auto next = [&lcg](std::size_t mod) {
    lcg = lcg * 1664525u + 1013904223u;
    return static_cast<std::size_t>((lcg >> 8) % mod);
  };
  const std::size_t np = pts.size();
  for (int it = 0; it < p.ransac_iterations; ++it) {
    // Three points spread around the ray fan.
    const std::size_t i0 = next(np);
    const std::size_t i1 = (i0 + np / 6 + next(np / 3 + 1)) % np;
    const std::size_t i2 = (i1 + np / 6 + next(np / 3 + 1)) % np;
    if (i0 == i1 || i1 == i2 || i0 == i2) continue;
    const Circle h = circle_from_3(pts[i0], pts[i1], pts[i2]);
    if (!h.ok || h.r < 0.3 * r0 || h.r > 2.0 * r0) continue;
    const double s = support(h);
    if (s > best_support) {
      best_support = s;
      best = h;
    }
  }
  if (!best.ok) return fallback();

  const CircleFit fit = irls_circle_fit(pts, Eigen::Vector3d(best.cx, best.cy, best.r), tau);
  if (!fit.ok) return fallback();
  const int min_inliers = std::max(6, static_cast<int>(p.min_inlier_fraction * pts.size()));
  if (fit.inliers < min_inliers) return fallback();
  Eigen::Vector3d x = fit.x;
  Eigen::Matrix3d cov = fit.s2 * fit.hess.inverse();
  double s2 = fit.s2;
  int inliers = fit.inliers;
  c->calibrated = false;
  if (calibrated) {
    // 5b. Calibrated: the cone through the edge rays, reported as the image circle of its full outline.
    const ConeFit cone = fit_cone(*camera_, pts, x, tau, p);
    if (cone.ok && cone.inliers >= min_inliers) {
      x = Eigen::Vector3d(cone.circle.u, cone.circle.v, cone.circle.radius);
      cov = cone.cov;
      s2 = cone.s2;
      inliers = cone.inliers;
      c->calibrated = true;
      ++diag->calibrated_fits;
    } else {
      ++diag->calibrated_fallbacks;
    }
  }
  if (x(2) < p.min_radius_px || x(2) > p.max_radius_px) return false;
  c->u = x(0);
  c->v = x(1);
  c->radius = x(2);
  c->inliers = inliers;
  c->rms_residual_px = std::sqrt(s2);
  const double f2 = p.sigma_floor_px * p.sigma_floor_px;
  c->centre_sigma = std::sqrt(0.5 * (cov(0, 0) + cov(1, 1)) + f2);
  c->radius_sigma = std::sqrt(cov(2, 2) + f2);
  c->fill_ratio = c->area / (M_PI * x(2) * x(2));
  c->fitted = true;
  // 6. Score: edge support around the whole circle, blob filling the circle, round contour, small residuals.
  const double coverage = static_cast<double>(inliers) / rays;
  const double fill = clamp01(1.0 - std::abs(1.0 - c->fill_ratio));
  const double rel_rms = c->rms_residual_px / (0.3 + 0.05 * x(2));
  c->score = std::sqrt(coverage) * fill * (0.5 + 0.5 * c->circularity) / (1.0 + rel_rms * rel_rms);
  c->score = clamp01(c->score);
  return true;
}

ImageInput image_from_buffer(std::uint32_t width, std::uint32_t height, std::uint32_t step,
                             const std::string& encoding, const std::uint8_t* data, std::size_t size) {
  ImageInput in;
  if (width == 0 || height == 0 || data == nullptr || size == 0) {
    in.status = ImageStatus::kEmpty;
    in.reason = "empty image";
    return in;
  }
  int channels = 0, code = -1;
  if (encoding == "bgr8") {
    channels = 3;
  } else if (encoding == "rgb8") {
    channels = 3;
    code = cv::COLOR_RGB2BGR;
  } else if (encoding == "mono8") {
    channels = 1;
    code = cv::COLOR_GRAY2BGR;
  } else if (encoding == "bgra8") {
    channels = 4;
    code = cv::COLOR_BGRA2BGR;
  } else if (encoding == "rgba8") {
    channels = 4;
    code = cv::COLOR_RGBA2BGR;
  } else {
    in.status = ImageStatus::kWrongEncoding;
    in.reason = "unsupported encoding '" + encoding + "'";
    return in;
  }
  if (width > 16384 || height > 16384 || std::uint64_t{step} < std::uint64_t{width} * channels) {
    in.status = ImageStatus::kTruncated;
    in.reason = "step " + std::to_string(step) + " too small for width " + std::to_string(width);
    return in;
  }
  if (std::uint64_t{step} * height > size) {
    in.status = ImageStatus::kTruncated;
    in.reason =
        "data has " + std::to_string(size) + " bytes, needs " + std::to_string(std::uint64_t{step} * height);
    return in;
  }
  const cv::Mat view(static_cast<int>(height), static_cast<int>(width), CV_8UC(channels),
                     const_cast<std::uint8_t*>(data), step);
  if (code < 0) {
    in.bgr = view;
  } else {
    cv::cvtColor(view, in.bgr, code);
  }
  return in;
}

cv::Mat draw_candidates(const cv::Mat& bgr, const std::vector<Candidate>& candidates) {
  cv::Mat out = bgr.clone();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Candidate& c = candidates[i];
    const cv::Scalar colour = i == 0 ? cv::Scalar(255, 0, 255) : cv::Scalar(255, 255, 0);
    const int shift = 4;
    const cv::Point centre(static_cast<int>(std::lround(c.u * 16)), static_cast<int>(std::lround(c.v * 16)));
    cv::circle(out, centre, static_cast<int>(std::lround(c.radius * 16)), colour, 1, cv::LINE_AA, shift);
    cv::drawMarker(out, cv::Point(static_cast<int>(c.u), static_cast<int>(c.v)), colour, cv::MARKER_CROSS, 5);
    char text[32];
    std::snprintf(text, sizeof(text), "%.2f", c.score);
    cv::putText(out, text, c.bbox.tl() + cv::Point(0, -3), cv::FONT_HERSHEY_SIMPLEX, 0.35, colour, 1);
  }
  return out;
}

}  // namespace msl::ball_detector
