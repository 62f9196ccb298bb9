#include "msl/evaluation/html_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace msl::evaluation {

namespace te = trajectory_estimator;

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (const char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string fmt(double v, int decimals = 2) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string fmt_opt(const std::optional<double>& v, int decimals = 3) {
  return v ? fmt(*v, decimals) : "&ndash;";
}

// Colour per track id: a fixed palette, repeated.
std::string track_colour(std::uint32_t id) {
  static const char* palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b",
                                  "#e377c2", "#17becf", "#bcbd22", "#7f7f7f", "#d62728"};
  return palette[id % 10];
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
  // Non-empty, padded by a fraction of the span (at least min_span overall).
  Range padded(double fraction, double min_span) const {
    Range r = valid() ? *this : Range{0.0, 1.0};
    double span = r.hi - r.lo;
    if (span < min_span) {
      const double mid = 0.5 * (r.lo + r.hi);
      r.lo = mid - 0.5 * min_span;
      r.hi = mid + 0.5 * min_span;
      span = min_span;
    }
    r.lo -= fraction * span;
    r.hi += fraction * span;
    return r;
  }
};

// Tick values of a linear axis: steps of 1, 2 or 5 x 10^k, about `target` of them.
std::vector<double> linear_ticks(double lo, double hi, int target = 6) {
  std::vector<double> out;
  const double raw = (hi - lo) / target;
  if (!(raw > 0)) return out;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
    out.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return out;
}

std::string tick_label(double v) {
  char b[32];
  if (v != 0 && (std::abs(v) >= 1e4 || std::abs(v) < 1e-2))
    std::snprintf(b, sizeof b, "%.0e", v);
  else
    std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// A 2-D plot: axes with ticks and grid, a clipped data area, and marks added in data coordinates.
class Plot {
 public:
  Plot(std::string title, Range x, Range y, bool log_y, std::string x_label, std::string y_label,
       int width = 560, int height = 380)
      : title_(std::move(title)),
        x_(x),
        y_(y),
        log_y_(log_y),
        x_label_(std::move(x_label)),
        y_label_(std::move(y_label)),
        w_(width),
        h_(height) {
    // Clip-path ids must be unique in the page: derived from the (unique) title.
    id_ = "plot-";
    for (const char c : title_) id_ += std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
  }
  // Equal scale on both axes (top view): widens the smaller range.
  void equal_aspect() {
    const double pw = w_ - left_ - kRight, ph = h_ - kTop - kBottom;
    const double sx = (x_.hi - x_.lo) / pw, sy = (y_.hi - y_.lo) / ph;
    const double s = std::max(sx, sy);
    const double cx = 0.5 * (x_.lo + x_.hi), cy = 0.5 * (y_.lo + y_.hi);
    x_ = {cx - 0.5 * s * pw, cx + 0.5 * s * pw};
    y_ = {cy - 0.5 * s * ph, cy + 0.5 * s * ph};
  }
  double px(double x) const { return left_ + (x - x_.lo) / (x_.hi - x_.lo) * (w_ - left_ - kRight); }
  double py(double y) const {
    const double lo = log_y_ ? std::log10(y_.lo) : y_.lo, hi = log_y_ ? std::log10(y_.hi) : y_.hi;
    const double v = log_y_ ? std::log10(std::max(y, 1e-300)) : y;
    return h_ - kBottom - (v - lo) / (hi - lo) * (h_ - kTop - kBottom);
  }
  void polyline(const std::vector<std::pair<double, double>>& pts, const std::string& colour,
                double width = 1.5, const std::string& dash = "", const std::string& tooltip = "") {
    if (pts.size() < 2) {
      if (pts.size() == 1) circle(pts[0].first, pts[0].second, 2.0, colour, tooltip);
      return;
    }
    body_ << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << width << "\"";
    if (!dash.empty()) body_ << " stroke-dasharray=\"" << dash << "\"";
    body_ << " points=\"";
    for (const auto& [x, y] : pts) body_ << fmt(px(x), 1) << "," << fmt(py(y), 1) << " ";
    body_ << "\">";
    if (!tooltip.empty()) body_ << "<title>" << esc(tooltip) << "</title>";
    body_ << "</polyline>\n";
  }
  void circle(double x, double y, double r, const std::string& colour, const std::string& tooltip = "",
              bool filled = true) {
    body_ << "<circle cx=\"" << fmt(px(x), 1) << "\" cy=\"" << fmt(py(y), 1) << "\" r=\"" << r << "\" "
          << (filled ? "fill=\"" + colour + "\""
                     : "fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.5\"")
          << ">";
    if (!tooltip.empty()) body_ << "<title>" << esc(tooltip) << "</title>";
    body_ << "</circle>\n";
  }
  void cross(double x, double y, double r, const std::string& colour, const std::string& tooltip = "") {
    const double cx = px(x), cy = py(y);
    body_ << "<path stroke=\"" << colour << "\" stroke-width=\"2.5\" d=\"M" << fmt(cx - r, 1) << " "
          << fmt(cy - r, 1) << "L" << fmt(cx + r, 1) << " " << fmt(cy + r, 1) << "M" << fmt(cx - r, 1) << " "
          << fmt(cy + r, 1) << "L" << fmt(cx + r, 1) << " " << fmt(cy - r, 1) << "\">";
    if (!tooltip.empty()) body_ << "<title>" << esc(tooltip) << "</title>";
    body_ << "</path>\n";
  }
  void rect(double x0, double y0, double x1, double y1, const std::string& fill, double opacity = 1.0,
            const std::string& tooltip = "", const std::string& stroke = "") {
    const double a = px(std::min(x0, x1)), b = px(std::max(x0, x1));
    const double c = py(std::max(y0, y1)), d = py(std::min(y0, y1));
    body_ << "<rect x=\"" << fmt(a, 1) << "\" y=\"" << fmt(c, 1) << "\" width=\""
          << fmt(std::max(0.5, b - a), 1) << "\" height=\"" << fmt(std::max(0.5, d - c), 1) << "\" fill=\""
          << fill << "\" fill-opacity=\"" << opacity << "\"";
    if (!stroke.empty()) body_ << " stroke=\"" << stroke << "\"";
    body_ << ">";
    if (!tooltip.empty()) body_ << "<title>" << esc(tooltip) << "</title>";
    body_ << "</rect>\n";
  }
  void hline(double y, const std::string& colour, const std::string& label, const std::string& dash = "6 4") {
    const double yy = py(y);
    body_ << "<line x1=\"" << left_ << "\" x2=\"" << w_ - kRight << "\" y1=\"" << fmt(yy, 1) << "\" y2=\""
          << fmt(yy, 1) << "\" stroke=\"" << colour << "\" stroke-width=\"1.2\" stroke-dasharray=\"" << dash
          << "\"/>\n";
    if (!label.empty())
      overlay_ << "<text x=\"" << w_ - kRight - 4 << "\" y=\"" << fmt(yy - 3, 1)
               << "\" text-anchor=\"end\" font-size=\"11\" fill=\"" << colour << "\">" << esc(label)
               << "</text>\n";
  }
  void vline(double x, const std::string& colour, const std::string& label, const std::string& dash = "4 4") {
    const double xx = px(x);
    body_ << "<line y1=\"" << kTop << "\" y2=\"" << h_ - kBottom << "\" x1=\"" << fmt(xx, 1) << "\" x2=\""
          << fmt(xx, 1) << "\" stroke=\"" << colour << "\" stroke-width=\"1\" stroke-dasharray=\"" << dash
          << "\"/>\n";
    if (!label.empty())
      overlay_ << "<text x=\"" << fmt(xx + 3, 1) << "\" y=\"" << kTop + 12 << "\" font-size=\"11\" fill=\""
               << colour << "\">" << esc(label) << "</text>\n";
  }
  // Text in data coordinates (unclipped).
  void label(double x, double y, const std::string& text, const std::string& anchor = "start",
             int size = 11) {
    overlay_ << "<text x=\"" << fmt(px(x), 1) << "\" y=\"" << fmt(py(y), 1) << "\" text-anchor=\"" << anchor
             << "\" font-size=\"" << size << "\" fill=\"#222\">" << esc(text) << "</text>\n";
  }
  void legend(const std::string& text, const std::string& colour, const std::string& dash = "") {
    legend_.push_back({text, colour, dash});
  }
  // Replaces the numeric y ticks by category labels at the given values (call before adding marks).
  void y_categories(std::vector<std::pair<double, std::string>> c, int left_margin_px = 110) {
    categories_ = std::move(c);
    left_ = left_margin_px;
  }
  std::string svg() const {
    std::ostringstream o;
    const double x0 = left_, x1 = w_ - kRight, y0 = kTop, y1 = h_ - kBottom;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"" << w_ << "\" height=\"" << h_
      << "\" viewBox=\"0 0 " << w_ << " " << h_ << "\" role=\"img\" aria-label=\"" << esc(title_) << "\">\n"
      << "<defs><clipPath id=\"" << id_ << "c\"><rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\""
      << x1 - x0 << "\" height=\"" << y1 - y0 << "\"/></clipPath></defs>\n"
      << "<rect x=\"0\" y=\"0\" width=\"" << w_ << "\" height=\"" << h_ << "\" fill=\"#fff\"/>\n"
      << "<text x=\"" << w_ / 2 << "\" y=\"16\" text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\">"
      << esc(title_) << "</text>\n";
    // Grid and ticks.
    o << "<g font-size=\"11\" fill=\"#333\">\n";
    for (const double t : linear_ticks(x_.lo, x_.hi)) {
      const double xx = px(t);
      o << "<line x1=\"" << fmt(xx, 1) << "\" x2=\"" << fmt(xx, 1) << "\" y1=\"" << y0 << "\" y2=\"" << y1
        << "\" stroke=\"#e4e4e4\"/><text x=\"" << fmt(xx, 1) << "\" y=\"" << y1 + 14
        << "\" text-anchor=\"middle\">" << tick_label(t) << "</text>\n";
    }
    std::vector<std::pair<double, std::string>> yt = categories_;
    if (yt.empty()) {
      if (log_y_) {
        for (double e = std::floor(std::log10(y_.lo)); e <= std::ceil(std::log10(y_.hi)); e += 1.0) {
          const double v = std::pow(10.0, e);
          if (v >= y_.lo * 0.999 && v <= y_.hi * 1.001) yt.emplace_back(v, tick_label(v));
        }
      } else {
        for (const double t : linear_ticks(y_.lo, y_.hi)) yt.emplace_back(t, tick_label(t));
      }
    }
    for (const auto& [v, text] : yt) {
      const double yy = py(v);
      o << "<line x1=\"" << x0 << "\" x2=\"" << x1 << "\" y1=\"" << fmt(yy, 1) << "\" y2=\"" << fmt(yy, 1)
        << "\" stroke=\"#e4e4e4\"/><text x=\"" << x0 - 4 << "\" y=\"" << fmt(yy + 4, 1)
        << "\" text-anchor=\"end\">" << esc(text) << "</text>\n";
    }
    o << "</g>\n<g clip-path=\"url(#" << id_ << "c)\">\n" << body_.str() << "</g>\n";
    o << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << x1 - x0 << "\" height=\"" << y1 - y0
      << "\" fill=\"none\" stroke=\"#555\"/>\n"
      << overlay_.str() << "<text x=\"" << (x0 + x1) / 2 << "\" y=\"" << h_ - 6
      << "\" text-anchor=\"middle\" font-size=\"12\">" << esc(x_label_) << "</text>\n"
      << "<text transform=\"translate(14," << (y0 + y1) / 2
      << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">" << esc(y_label_) << "</text>\n";
    // Legend, top right inside the plot.
    double ly = y0 + 14;
    for (const auto& e : legend_) {
      o << "<line x1=\"" << x1 - 150 << "\" x2=\"" << x1 - 130 << "\" y1=\"" << ly - 4 << "\" y2=\"" << ly - 4
        << "\" stroke=\"" << e.colour << "\" stroke-width=\"3\""
        << (e.dash.empty() ? "" : " stroke-dasharray=\"" + e.dash + "\"") << "/><text x=\"" << x1 - 126
        << "\" y=\"" << ly << "\" font-size=\"11\">" << esc(e.text) << "</text>\n";
      ly += 14;
    }
    o << "</svg>\n";
    return o.str();
  }

 private:
  static constexpr int kRight = 12, kTop = 26, kBottom = 36;
  int left_ = 56;  // left margin [px], wider for category labels
  struct LegendEntry {
    std::string text, colour, dash;
  };
  std::string title_;
  Range x_, y_;
  bool log_y_;
  std::string x_label_, y_label_;
  int w_, h_;
  std::string id_;
  std::ostringstream body_, overlay_;
  std::vector<LegendEntry> legend_;
  std::vector<std::pair<double, std::string>> categories_;
};

bool is_confirmed(const te::TrackOutput& t) {
  return t.phase == te::TrackPhase::kMl || t.phase == te::TrackPhase::kEkf;
}

struct TrackPoints {
  std::vector<std::array<double, 4>> p;  // t [s], x, y, z
  bool ball = false;
};

}  // namespace

std::string html_report(const RunResult& run, const Metrics& m, const ReportOptions& options) {
  const TimeNs t0 = run.frames.empty() ? 0 : run.frames.front().stamp;
  const auto secs = [&](TimeNs t) { return to_seconds(t - t0); };
  std::set<std::uint32_t> ball_ids;
  for (const auto& t : m.confirmed_tracks)
    if (t.ball) ball_ids.insert(t.id);

  // Confirmed track positions per track.
  std::map<std::uint32_t, TrackPoints> tracks;
  for (const FrameRecord& f : run.frames)
    for (const te::TrackOutput& t : f.tracks) {
      if (!is_confirmed(t)) continue;
      auto& tp = tracks[t.id];
      tp.ball = ball_ids.count(t.id) > 0;
      tp.p.push_back({secs(f.stamp), t.estimate.state[0], t.estimate.state[1], t.estimate.state[2]});
    }
  // True ball, split into flight pieces for the plots (the resting ball is a dot).
  std::vector<std::vector<std::array<double, 4>>> flights_truth;
  const auto truths = ball_truths(run);
  for (const auto* truth : truths) {
    bool flying = false;
    for (const BallTruth& b : *truth) {
      const bool f = ball_in_flight(b, run.ball_radius_m);
      if (f && !flying) flights_truth.emplace_back();
      if (f) flights_truth.back().push_back({secs(b.stamp), b.position.x(), b.position.y(), b.position.z()});
      flying = f;
    }
  }
  const std::string title = options.title.empty() ? "msl-eval: " + run.info.name : options.title;

  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << esc(title)
       << "</title>\n<style>\n"
          "body{font-family:sans-serif;margin:16px;color:#222;background:#fafafa}\n"
          "h1{font-size:20px;margin:4px 0}h2{font-size:16px;margin:18px 0 6px}\n"
          "table{border-collapse:collapse;font-size:13px;background:#fff}\n"
          "td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}th{background:#eee}\n"
          ".plots{display:flex;flex-wrap:wrap;gap:10px}.plot{border:1px solid #ccc}\n"
          ".ok{color:#2a7a2a}.bad{color:#b22}pre{background:#fff;border:1px solid #ccc;padding:6px;"
          "font-size:12px;overflow-x:auto}\n#js-status{font-size:11px;color:#888}\n"
          "</style>\n<script>\nwindow.addEventListener('error', function (e) {\n"
          "  var s = document.getElementById('js-status');\n"
          "  if (s) { s.textContent = 'js error: ' + e.message; s.setAttribute('data-errors', '1'); }\n"
          "});\n</script>\n</head>\n<body>\n";
  html << "<h1>" << esc(title) << "</h1>\n<p>dataset <code>" << esc(run.info.root)
       << "</code>: " << m.detection.frames << " frames (" << m.detection.frames_processed
       << " with a camera pose), " << run.imu_samples << " IMU and " << run.joint_samples
       << " joint samples; "
       << (m.has_truth ? "ground truth present." : "no ground truth (ball0): no flight metrics.") << "</p>\n";
  if (!run.unreadable.empty()) {
    html << "<p class=\"bad\">" << run.unreadable.size() << " image(s) skipped:</p>\n<ul>\n";
    for (const auto& u : run.unreadable) html << "<li><code>" << esc(u) << "</code></li>\n";
    html << "</ul>\n";
  }

  // Per-flight table.
  if (m.has_truth) {
    html << "<h2>Flights</h2>\n<table><tr><th>flight</th><th>ball</th><th>kick "
            "[s]</th><th>track</th><th>frames to track"
            "</th><th>first detection [frame]</th><th>frames from detection</th><th>true landing (x, y) "
            "[m]</th>"
            "<th>error @10 f [m]</th><th>error @20 f [m]</th><th>error @last [m]</th><th>false "
            "tracks</th></tr>\n";
    int n = 0;
    for (const FlightMetrics& f : m.flights) {
      const FlightResult& r = f.result;
      html << "<tr><td>" << ++n << "</td><td>" << r.ball << "</td><td>" << fmt(secs(r.kick))
           << "</td><td class=\"" << (r.track_id ? "ok\">" + std::to_string(*r.track_id) : "bad\">none")
           << "</td><td>" << (r.track_id ? std::to_string(r.frames_to_confirm) : "&ndash;") << "</td><td>"
           << (f.first_detection_frame > 0 ? std::to_string(f.first_detection_frame) : "&ndash;")
           << "</td><td>"
           << (f.frames_from_detection >= 0 ? std::to_string(f.frames_from_detection) : "&ndash;")
           << "</td><td>"
           << (r.landing ? "(" + fmt(r.true_landing.x()) + ", " + fmt(r.true_landing.y()) + ")" : "in flight")
           << "</td><td>" << fmt_opt(r.error_at_10_frames) << "</td><td>" << fmt_opt(r.error_at_20_frames)
           << "</td><td>" << fmt_opt(r.error_last_frame) << "</td><td class=\""
           << (r.false_tracks.empty() ? "ok" : "bad") << "\">" << r.false_tracks.size() << "</td></tr>\n";
    }
    if (m.flights.empty()) html << "<tr><td colspan=\"12\">no kick in the ground truth</td></tr>\n";
    html << "</table>\n<p>False tracks over the whole run: <span class=\""
         << (m.false_tracks.empty() ? "ok\">none" : "bad\">" + std::to_string(m.false_tracks.size()))
         << "</span>";
    for (const auto id : m.false_tracks) html << " #" << id;
    html << ". Match radius " << fmt(m.match_radius_m) << " m.</p>\n";
  }
  const DetectionStats& d = m.detection;
  html << "<h2>Detections and consistency</h2>\n<table><tr><th>frames</th><th>with candidates</th>"
          "<th>candidates</th><th>ball visible</th><th>ball detected</th><th>other candidates</th>"
          "<th>NIS updates</th><th>NIS mean (3)</th><th>NIS inside ["
       << fmt(m.nis_all.lower, 3) << ", " << fmt(m.nis_all.upper, 2)
       << "] (95 %)</th><th>ball-track NIS mean</th></tr>\n<tr><td>" << d.frames << "</td><td>"
       << d.frames_with_candidates << "</td><td>" << d.candidates << "</td><td>"
       << (m.has_truth ? std::to_string(d.ball_visible_frames) : "&ndash;") << "</td><td>"
       << (m.has_truth ? std::to_string(d.ball_detected_frames) : "&ndash;") << "</td><td>"
       << (m.has_truth ? std::to_string(d.other_candidates) : "&ndash;") << "</td><td>" << m.nis_all.count
       << "</td><td>" << fmt(m.nis_all.mean) << "</td><td>" << fmt(100 * m.nis_all.fraction_inside, 1)
       << " %</td><td>" << (m.nis_ball.count ? fmt(m.nis_ball.mean) : "&ndash;") << "</td></tr>\n</table>\n";

  html << "<h2>Trajectories</h2>\n<div class=\"plots\">\n";
  // Top view.
  {
    Range xr, yr;
    for (const auto& fl : flights_truth)
      for (const auto& p : fl) xr.add(p[1]), yr.add(p[2]);
    for (const auto& [id, tp] : tracks)
      for (const auto& p : tp.p) xr.add(p[1]), yr.add(p[2]);
    for (const RobotTruth& r : run.robot_truth) xr.add(r.pose.x_m), yr.add(r.pose.y_m);
    for (const FrameRecord& f : run.frames)
      if (f.camera_position) xr.add(f.camera_position->x()), yr.add(f.camera_position->y());
    if (!run.ball_truth.empty())
      xr.add(run.ball_truth.front().position.x()), yr.add(run.ball_truth.front().position.y());
    Plot top("Top view", xr.padded(0.08, 2.0), yr.padded(0.08, 2.0), false, "world x [m]", "world y [m]");
    top.equal_aspect();
    const double L = options.field_length_m / 2, W = options.field_width_m / 2;
    top.polyline({{-L, -W}, {L, -W}, {L, W}, {-L, W}, {-L, -W}}, "#6a6", 1.5);
    top.polyline({{0, -W}, {0, W}}, "#6a6", 1.0);
    top.legend("true ball", "#000");
    if (!run.robot_truth.empty()) {
      std::vector<std::pair<double, double>> pts;
      for (const RobotTruth& r : run.robot_truth) pts.emplace_back(r.pose.x_m, r.pose.y_m);
      top.polyline(pts, "#aaa", 4.0, "", "robot (truth)");
      top.circle(pts.front().first, pts.front().second, 5, "#888", "robot start");
      top.legend("robot (truth)", "#aaa");
    }
    {
      std::vector<std::pair<double, double>> pts;
      for (const FrameRecord& f : run.frames)
        if (f.camera_position) pts.emplace_back(f.camera_position->x(), f.camera_position->y());
      top.polyline(pts, "#555", 1.0, "2 2", "camera (fused)");
    }
    if (!run.ball_truth.empty())
      top.circle(run.ball_truth.front().position.x(), run.ball_truth.front().position.y(), 4, "#000",
                 "ball at start", false);
    for (const auto& fl : flights_truth) {
      std::vector<std::pair<double, double>> pts;
      for (const auto& p : fl) pts.emplace_back(p[1], p[2]);
      top.polyline(pts, "#000", 2.0, "", "true ball in flight");
    }
    for (const auto& [id, tp] : tracks) {
      std::vector<std::pair<double, double>> pts;
      for (const auto& p : tp.p) pts.emplace_back(p[1], p[2]);
      const std::string name = "track " + std::to_string(id) +
                               (tp.ball       ? " (ball)"
                                : m.has_truth ? " (false)"
                                              : "");
      top.polyline(pts, track_colour(id), 2.0, tp.ball || !m.has_truth ? "" : "5 3", name);
      top.legend(name, track_colour(id), tp.ball || !m.has_truth ? "" : "5 3");
    }
    // Predicted impact points of the ball tracks (one dot per frame) and the true landing points.
    for (const FrameRecord& f : run.frames)
      for (const te::TrackOutput& t : f.tracks)
        if (is_confirmed(t) && t.impact && (ball_ids.count(t.id) || !m.has_truth))
          top.circle(t.impact->point.x(), t.impact->point.y(), 2.0, track_colour(t.id),
                     "predicted impact, track " + std::to_string(t.id) + " at " + fmt(secs(f.stamp)) + " s");
    for (const FlightMetrics& f : m.flights)
      if (f.result.landing)
        top.cross(
            f.result.true_landing.x(), f.result.true_landing.y(), 6, "#d00",
            "true landing (" + fmt(f.result.true_landing.x()) + ", " + fmt(f.result.true_landing.y()) + ")");
    top.legend("true landing (x)", "#d00");
    html << top.svg();
  }
  // Side view: height against the horizontal axis the flights move most along.
  {
    Range fx, fy;
    for (const auto& fl : flights_truth)
      for (const auto& p : fl) fx.add(p[1]), fy.add(p[2]);
    if (!fx.valid())
      for (const auto& [id, tp] : tracks)
        for (const auto& p : tp.p) fx.add(p[1]), fy.add(p[2]);
    const int axis = (fy.valid() && fx.valid() && fy.hi - fy.lo > fx.hi - fx.lo) ? 2 : 1;
    Range hr, zr;
    zr.add(0.0);
    for (const auto& fl : flights_truth)
      for (const auto& p : fl) hr.add(p[axis]), zr.add(p[3]);
    for (const auto& [id, tp] : tracks)
      for (const auto& p : tp.p) hr.add(p[axis]), zr.add(p[3]);
    Plot side("Side view", hr.padded(0.05, 2.0), zr.padded(0.08, 1.0), false,
              axis == 1 ? "world x [m]" : "world y [m]", "height z [m]");
    side.hline(0.0, "#6a6", "floor", "1 0");
    side.legend("true ball", "#000");
    for (const auto& fl : flights_truth) {
      std::vector<std::pair<double, double>> pts;
      for (const auto& p : fl) pts.emplace_back(p[axis], p[3]);
      side.polyline(pts, "#000", 2.0, "", "true ball in flight");
    }
    for (const auto& [id, tp] : tracks) {
      std::vector<std::pair<double, double>> pts;
      for (const auto& p : tp.p) pts.emplace_back(p[axis], p[3]);
      const std::string name = "track " + std::to_string(id) +
                               (tp.ball       ? " (ball)"
                                : m.has_truth ? " (false)"
                                              : "");
      side.polyline(pts, track_colour(id), 2.0, tp.ball || !m.has_truth ? "" : "5 3", name);
      for (const auto& p : pts) side.circle(p.first, p.second, 1.8, track_colour(id));
      side.legend(name, track_colour(id), tp.ball || !m.has_truth ? "" : "5 3");
    }
    html << side.svg();
  }
  html << "</div>\n<h2>Prediction and timeline</h2>\n<div class=\"plots\">\n";
  // Landing-point error against frames since the kick.
  {
    Range xr, yr;
    xr.add(0.0);
    xr.add(20.0);
    yr.add(0.15);
    for (const FlightMetrics& f : m.flights)
      for (const auto& [k, e] : f.result.error_by_frame) xr.add(k), yr.add(std::max(e, 1e-3));
    Range ylog{std::pow(10.0, std::floor(std::log10(yr.lo))), std::pow(10.0, std::ceil(std::log10(yr.hi)))};
    if (ylog.hi <= ylog.lo * 10) ylog.hi = ylog.lo * 10;
    Plot err("Landing-point prediction error", xr.padded(0.03, 5.0), ylog, true, "frames since the kick",
             "|predicted - true landing| [m]");
    err.hline(0.15, "#d00", "0.15 m");
    err.vline(10, "#888", "10");
    err.vline(20, "#888", "20");
    int n = 0;
    for (const FlightMetrics& f : m.flights) {
      ++n;
      std::vector<std::pair<double, double>> pts;
      for (const auto& [k, e] : f.result.error_by_frame) pts.emplace_back(k, std::max(e, 1e-3));
      const std::string colour = f.result.track_id ? track_colour(*f.result.track_id) : "#000";
      err.polyline(pts, colour, 2.0, "", "flight " + std::to_string(n));
      for (const auto& [k, e] : pts)
        err.circle(k, e, 2.2, colour,
                   "flight " + std::to_string(n) + ", frame " + fmt(k, 0) + ": " + fmt(e, 3) + " m");
      err.legend("flight " + std::to_string(n) +
                     (f.result.track_id ? " (track " + std::to_string(*f.result.track_id) + ")" : ""),
                 colour);
    }
    if (m.flights.empty() || !m.has_truth)
      err.label(10, 1.0, m.has_truth ? "no flight" : "no ground truth", "middle", 14);
    html << err.svg();
  }
  // Timeline: candidates per frame, true flights, and one row per track coloured by phase.
  {
    std::vector<std::uint32_t> ids;
    for (const FrameRecord& f : run.frames)
      for (const te::TrackOutput& t : f.tracks)
        if (std::find(ids.begin(), ids.end(), t.id) == ids.end()) ids.push_back(t.id);
    const double rows = 2.0 + static_cast<double>(ids.size());
    Range tr;
    for (const FrameRecord& f : run.frames) tr.add(secs(f.stamp));
    Plot tl("Timeline of detections and tracks", tr.padded(0.01, 1.0), Range{0.0, rows}, false,
            "time since the first frame [s]", "", 560, std::max(220, 60 + 26 * static_cast<int>(rows)));
    std::vector<std::pair<double, std::string>> cats{{0.5, "candidates"}, {1.5, "true flight"}};
    for (std::size_t i = 0; i < ids.size(); ++i)
      cats.emplace_back(2.5 + static_cast<double>(i), "track " + std::to_string(ids[i]) +
                                                          (ball_ids.count(ids[i]) ? " (ball)"
                                                           : m.has_truth          ? " (false)"
                                                                                  : ""));
    tl.y_categories(cats);
    const double frame_dt = run.info.camera_rate_hz > 0 ? 1.0 / run.info.camera_rate_hz : 1.0 / 30;
    std::size_t max_c = 1;
    for (const FrameRecord& f : run.frames) max_c = std::max(max_c, f.candidates.size());
    for (const FrameRecord& f : run.frames) {
      const double t = secs(f.stamp);
      std::size_t balls = 0;
      for (const auto& c : f.candidates) balls += c.ball ? 1 : 0;
      const double h_all = 0.9 * static_cast<double>(f.candidates.size()) / static_cast<double>(max_c);
      const double h_ball = 0.9 * static_cast<double>(balls) / static_cast<double>(max_c);
      if (h_all > 0)
        tl.rect(t, 0.05, t + 0.8 * frame_dt, 0.05 + h_all, "#999", 1.0,
                fmt(t) + " s: " + std::to_string(f.candidates.size()) + " candidates, " +
                    std::to_string(balls) + " on the true ball");
      if (h_ball > 0) tl.rect(t, 0.05, t + 0.8 * frame_dt, 0.05 + h_ball, "#2a2", 1.0);
      if (!f.processed) tl.rect(t, 0.0, t + 0.8 * frame_dt, 0.05, "#d00", 1.0, "no camera pose");
    }
    for (const FlightMetrics& f : m.flights) {
      const double a = secs(f.result.kick);
      const double b = f.result.landing ? secs(f.result.landing) : tr.hi;
      tl.rect(a, 1.1, b, 1.9, "#000", 0.75, "flight: kick " + fmt(a) + " s, landing " + fmt(b) + " s");
    }
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const double y = 2.0 + static_cast<double>(i);
      for (const FrameRecord& f : run.frames)
        for (const te::TrackOutput& t : f.tracks) {
          if (t.id != ids[i]) continue;
          const char* colour = t.phase == te::TrackPhase::kEkf  ? "#2a7"
                               : t.phase == te::TrackPhase::kMl ? "#e90"
                                                                : "#bbb";
          const double s = secs(f.stamp);
          tl.rect(s, y + 0.15, s + frame_dt, y + 0.85, colour, t.updated ? 1.0 : 0.45,
                  "track " + std::to_string(t.id) + " " + trajectory_estimator::to_string(t.phase) + " at " +
                      fmt(s) + " s" + (t.updated ? "" : " (no update)"));
        }
    }
    tl.legend("ml", "#e90");
    tl.legend("ekf", "#2a7");
    tl.legend("lost", "#bbb");
    tl.legend("candidates on the ball", "#2a2");
    html << tl.svg();
  }
  // NIS over time with the chi-square(3) 95 % bounds.
  {
    Range tr, nr;
    for (const FrameRecord& f : run.frames) tr.add(secs(f.stamp));
    nr.add(m.nis_all.lower);
    nr.add(m.nis_all.upper);
    std::map<std::uint32_t, std::vector<std::pair<double, double>>> pts;
    for (const FrameRecord& f : run.frames)
      for (const te::TrackOutput& t : f.tracks)
        if (t.phase == te::TrackPhase::kEkf && t.updated && t.nis > 0) {
          pts[t.id].emplace_back(secs(f.stamp), t.nis);
          nr.add(t.nis);
        }
    Range nlog{std::pow(10.0, std::floor(std::log10(std::max(nr.lo, 1e-4)))),
               std::pow(10.0, std::ceil(std::log10(nr.hi)))};
    const Range tp = tr.padded(0.01, 1.0);
    Plot nis("NIS of EKF updates (3 dof)", tp, nlog, true, "time since the first frame [s]", "NIS");
    nis.hline(m.nis_all.lower, "#d00", "2.5 %: " + fmt(m.nis_all.lower, 3));
    nis.hline(m.nis_all.upper, "#d00", "97.5 %: " + fmt(m.nis_all.upper, 2));
    nis.hline(3.0, "#888", "mean 3", "2 3");
    for (const auto& [id, p] : pts) {
      nis.polyline(p, track_colour(id), 1.0, "3 2");
      for (const auto& [t, v] : p)
        nis.circle(t, v, 2.5, track_colour(id),
                   "track " + std::to_string(id) + " at " + fmt(t) + " s: NIS " + fmt(v, 2));
      nis.legend("track " + std::to_string(id), track_colour(id));
    }
    if (pts.empty()) nis.label(0.5 * (tp.lo + tp.hi), 1.0, "no EKF update", "middle", 14);
    html << nis.svg();
  }
  html << "</div>\n";
  // The fused camera pose at each image stamp against the truth: a stamp/pose misalignment while turning
  // shows here first (1 rad/s and 5 ms are 5 mrad, 4 cm at 8 m).
  if (m.camera_pose.frames > 0) {
    Range tr, er;
    std::vector<std::pair<double, double>> pts;
    for (const FrameRecord& f : run.frames) {
      if (!f.camera_rotation_error_rad) continue;
      pts.emplace_back(secs(f.stamp), *f.camera_rotation_error_rad * 1e3);
      tr.add(pts.back().first);
      er.add(pts.back().second);
    }
    er.add(0.0);
    html << "<h2>Camera pose at the image stamps</h2>\n<p>Against the truth (robot0, kicker joint, mount): "
            "rotation "
         << "median " << fmt(m.camera_pose.rotation_median_mrad, 2) << " mrad, 95 % "
         << fmt(m.camera_pose.rotation_p95_mrad, 2) << " mrad, max "
         << fmt(m.camera_pose.rotation_max_mrad, 2) << " mrad over " << m.camera_pose.frames
         << " frames; position median " << fmt(m.camera_pose.position_median_m * 100.0, 1) << " cm, max "
         << fmt(m.camera_pose.position_max_m * 100.0, 1) << " cm.</p>\n<div class=\"plots\">\n";
    Plot pe("camera rotation error per frame", tr.padded(0.01, 1.0), er.padded(0.05, 0.5), false,
            "time since the first frame [s]", "error [mrad]");
    pe.polyline(pts, "#36c", 1.5);
    html << pe.svg() << "</div>\n";
  }
  // Every track's life: confirmed ones in full, the rest counted by how they ended and listed below.
  {
    const TimeNs t0 = run.frames.empty() ? 0 : run.frames.front().stamp;
    const auto life_row = [&](const TrackLife& l) {
      std::ostringstream r;
      r << "<tr><td>" << l.id << "</td><td>" << fmt(to_seconds(l.created - t0)) << "</td><td>";
      for (std::size_t e = 0; e < l.events.size(); ++e)
        r << (e ? "<br>" : "") << fmt(to_seconds(l.events[e].stamp - t0))
          << " s: " << esc(describe(l.events[e])) << " [" << l.events[e].measurements << " meas.]";
      r << "</td><td>" << esc(l.end) << "</td></tr>\n";
      return r.str();
    };
    const char* head = "<table><tr><th>track</th><th>created [s]</th><th>life</th><th>ended</th></tr>\n";
    html << "<h2>Track lives</h2>\n" << head;
    std::map<std::string, int> others;
    std::string rest;
    for (const TrackLife& l : m.lives) {
      if (l.confirmed) {
        html << life_row(l);
      } else {
        std::string why = l.end.substr(0, l.end.find(" ("));
        why = why.substr(0, why.find(" after"));
        ++others[why];
        rest += life_row(l);
      }
    }
    html << "</table>\n<p>Never confirmed: ";
    bool first = true;
    for (const auto& [why, n] : others) {
      html << (first ? "" : ", ") << n << " " << esc(why);
      first = false;
    }
    if (others.empty()) html << "none";
    html << ".</p>\n<details><summary>every unconfirmed track</summary>\n"
         << head << rest << "</table></details>\n";
  }
  if (m.has_truth) html << "<h2>msl_sim_report table</h2>\n<pre>" << esc(m.table) << "</pre>\n";
  html << "<p id=\"js-status\" data-errors=\"0\">js: not run</p>\n<script>\n(function () {\n"
          "  var s = document.getElementById('js-status');\n"
          "  if (s.getAttribute('data-errors') === '0')\n"
          "    s.textContent = 'js: ok, ' + document.querySelectorAll('svg.plot').length + ' plots';\n"
          "})();\n</script>\n</body>\n</html>\n";
  return html.str();
}

}  // namespace msl::evaluation
