#include "msl/evaluation/offline_metrics.hpp"

#include "msl/dataset/track_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "msl/geometry/sphere_outline.hpp"
#include "msl/trajectory_estimator/chi_square.hpp"
#include "msl/trajectory_estimator/measurement.hpp"

namespace msl::evaluation {

namespace te = trajectory_estimator;

namespace {

bool confirmed(const te::TrackOutput& t) {
  return t.phase == te::TrackPhase::kMl || t.phase == te::TrackPhase::kEkf;
}

double quantile_sorted(const std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

// JSON numbers: finite with enough digits, else null.
std::string num(double v, int digits = 6) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}
std::string num(const std::optional<double>& v) { return v ? num(*v) : "null"; }

std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

std::string nis_json(const NisStats& s) {
  std::ostringstream o;
  o << "{\"count\": " << s.count << ", \"mean\": " << num(s.mean) << ", \"median\": " << num(s.median)
    << ", \"p95\": " << num(s.p95) << ", \"fraction_inside_95\": " << num(s.fraction_inside)
    << ", \"bounds\": [" << num(s.lower) << ", " << num(s.upper) << "]}";
  return o.str();
}

MeasurementStats measurement_stats(const RunResult& run) {
  MeasurementStats s;
  const auto truths = ball_truths(run);
  const geometry::PinholeCamera camera = pinhole_camera(run.info.camera);
  const double radius_m = run.ball_radius_m;
  std::vector<double> radius_px, radius_fraction, range_fraction, range_z, bearing_mrad;
  for (const FrameRecord& f : run.frames) {
    if (!f.camera_pose) continue;
    for (const CandidateRecord& c : f.candidates) {
      if (c.ball_index < 0 || static_cast<std::size_t>(c.ball_index) >= truths.size()) continue;
      const auto b = interpolate_truth(*truths[static_cast<std::size_t>(c.ball_index)], f.stamp);
      if (!b || !ball_in_flight(*b, radius_m)) continue;
      const Eigen::Vector3d to_ball = b->position - f.camera_pose->translation;
      const double range = to_ball.norm();
      if (!(range > radius_m)) continue;
      const Eigen::Vector3d axis = (f.camera_pose->rotation.inverse() * to_ball).normalized();
      const auto silhouette = geometry::cone_outline_circle(camera, axis, std::asin(radius_m / range));
      te::BallCandidate bc;
      bc.u_px = c.u_px;
      bc.v_px = c.v_px;
      bc.radius_px = c.radius_px;
      bc.sigma_center_px = c.centre_sigma_px;
      bc.sigma_radius_px = c.radius_sigma_px;
      const auto mr =
          te::make_measurement(bc, f.stamp, camera, *f.camera_pose, te::MeasurementParams{}, radius_m);
      if (!silhouette || !mr.measurement) continue;
      const te::Measurement& z = *mr.measurement;
      radius_px.push_back(c.radius_px - silhouette->radius);
      radius_fraction.push_back(radius_px.back() / silhouette->radius);
      range_fraction.push_back((z.z[0] - range) / range);
      range_z.push_back((z.z[0] - range) / std::sqrt(z.covariance(0, 0)));
      const Eigen::Vector3d ray = (z.point - z.camera_position).normalized();
      bearing_mrad.push_back(1e3 * std::atan2(ray.cross(to_ball).norm(), ray.dot(to_ball)));
    }
  }
  s.count = radius_px.size();
  if (s.count == 0) return s;
  const auto mean = [](const std::vector<double>& v) {
    double sum = 0.0;
    for (const double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  };
  const auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return quantile_sorted(v, q);
  };
  s.radius_error_mean_px = mean(radius_px);
  s.radius_error_median_px = quantile(radius_px, 0.5);
  s.radius_error_mean_fraction = mean(radius_fraction);
  s.range_error_mean_fraction = mean(range_fraction);
  s.range_error_median_fraction = quantile(range_fraction, 0.5);
  s.range_normalized_mean = mean(range_z);
  double sq = 0.0;
  for (const double x : range_z) sq += x * x;
  s.range_normalized_rms = std::sqrt(sq / static_cast<double>(range_z.size()));
  s.bearing_error_median_mrad = quantile(bearing_mrad, 0.5);
  s.bearing_error_p95_mrad = quantile(bearing_mrad, 0.95);
  return s;
}

}  // namespace

std::string describe(const MeasurementStats& s) {
  if (s.count == 0) return {};
  char b[256];
  std::snprintf(
      b, sizeof b,
      "%zu candidates of the ball in flight: range from the radius %+.2f %% (median, %+.2f %% mean, "
      "%.2f of its sigma RMS), bearing %.2f mrad (median)",
      s.count, 100.0 * s.range_error_median_fraction, 100.0 * s.range_error_mean_fraction,
      s.range_normalized_rms, s.bearing_error_median_mrad);
  return b;
}

NisStats nis_stats(std::vector<double> values, double dof) {
  NisStats s;
  s.lower = te::chi_square_quantile(0.025, dof);
  s.upper = te::chi_square_quantile(0.975, dof);
  s.count = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  std::size_t inside = 0;
  for (const double v : values) {
    sum += v;
    if (v >= s.lower && v <= s.upper) ++inside;
  }
  s.mean = sum / static_cast<double>(values.size());
  s.median = quantile_sorted(values, 0.5);
  s.p95 = quantile_sorted(values, 0.95);
  s.fraction_inside = static_cast<double>(inside) / static_cast<double>(values.size());
  return s;
}

Metrics compute_metrics(const RunResult& run, double match_radius_m, TimeNs frame_period) {
  Metrics m;
  m.match_radius_m = match_radius_m;
  m.has_truth = !run.ball_truth.empty();
  FlightEvaluator evaluator(match_radius_m, run.ball_radius_m);
  evaluator.count_frames_by_period(frame_period);
  const auto truths = ball_truths(run);
  std::vector<std::size_t> next_truth(truths.size(), 0);
  const auto add_truth_through = [&](TimeNs stamp) {
    for (std::size_t ball = 0; ball < truths.size(); ++ball) {
      const std::vector<BallTruth>& truth = *truths[ball];
      std::size_t& next = next_truth[ball];
      const auto add = [&](const BallTruth& b) {
        evaluator.add_truth({b.stamp, b.position, b.velocity, ball_in_flight(b, run.ball_radius_m)},
                            static_cast<int>(ball));
      };
      while (next < truth.size() && truth[next].stamp <= stamp) add(truth[next++]);
      // One sample beyond the frame, so the evaluator can interpolate at its stamp.
      if (next < truth.size()) add(truth[next++]);
    }
  };

  DetectionStats& d = m.detection;
  d.frames_unreadable = run.frames_unreadable;
  std::map<std::uint32_t, TrackSummary> tracks;
  // Per ball and processed frame: (stamp, the ball detected), for the detection-relative timing of flights.
  std::vector<std::vector<std::pair<TimeNs, bool>>> processed_frames(truths.size());
  for (const FrameRecord& f : run.frames) {
    ++d.frames;
    d.candidates += f.candidates.size();
    if (!f.candidates.empty()) ++d.frames_with_candidates;
    const bool detected = std::any_of(f.candidates.begin(), f.candidates.end(),
                                      [](const CandidateRecord& c) { return c.ball_index == 0; });
    if (m.has_truth) {
      for (const auto& c : f.candidates)
        if (!c.ball) ++d.other_candidates;
      if (f.true_ball_px) {
        ++d.ball_visible_frames;
        if (detected) ++d.ball_detected_frames;
      }
    }
    if (!f.processed) continue;
    ++d.frames_processed;
    for (std::size_t ball = 0; ball < truths.size(); ++ball)
      processed_frames[ball].emplace_back(
          f.stamp, std::any_of(f.candidates.begin(), f.candidates.end(), [&](const CandidateRecord& c) {
            return c.ball_index == static_cast<int>(ball);
          }));
    add_truth_through(f.stamp);
    std::vector<TrackSample> samples;
    std::vector<BallTruth> balls_now;  // every ball's true position at the frame
    for (const auto* truth : truths)
      if (const auto b = interpolate_truth(*truth, f.stamp)) balls_now.push_back(*b);
    for (const te::TrackOutput& t : f.tracks) {
      TrackSample s;
      s.id = t.id;
      s.confirmed = confirmed(t);
      s.position = t.estimate.state.head<3>();
      s.has_impact = t.impact.has_value();
      if (t.impact) s.impact = t.impact->point;
      samples.push_back(s);
      if (!s.confirmed) continue;
      TrackSummary& ts = tracks[t.id];
      if (ts.confirmed_updates == 0) {
        ts.id = t.id;
        ts.first_confirmed = f.stamp;
      }
      ++ts.confirmed_updates;
      ts.last_update = f.stamp;
      if (std::any_of(balls_now.begin(), balls_now.end(),
                      [&](const BallTruth& b) { return (s.position - b.position).norm() < match_radius_m; }))
        ++ts.near_ball;
    }
    evaluator.add_frame(f.stamp, samples);
  }
  add_truth_through(std::numeric_limits<TimeNs>::max());

  for (const FlightResult& r : evaluator.results(true)) {
    FlightMetrics fm;
    fm.result = r;
    fm.first_detection_frame =
        first_detection_frame(processed_frames.at(static_cast<std::size_t>(r.ball)), r, frame_period);
    if (r.track_id && fm.first_detection_frame > 0)
      fm.frames_from_detection = r.frames_to_confirm - fm.first_detection_frame + 1;
    m.flights.push_back(fm);
  }
  for (auto& [id, ts] : tracks) {
    const auto track_id = id;  // a lambda cannot capture a structured binding before C++20 (clang)
    const bool followed_flight = std::any_of(m.flights.begin(), m.flights.end(), [&](const FlightMetrics& f) {
      return f.result.track_id && *f.result.track_id == track_id;
    });
    ts.ball = followed_flight || (m.has_truth && 2 * ts.near_ball > ts.confirmed_updates);
    if (m.has_truth && !ts.ball) m.false_tracks.push_back(id);
    m.confirmed_tracks.push_back(ts);
  }

  std::vector<double> all, ball;
  for (const FrameRecord& f : run.frames) {
    for (const te::TrackOutput& t : f.tracks) {
      if (t.phase != te::TrackPhase::kEkf || !t.updated || !(t.nis > 0.0)) continue;
      all.push_back(t.nis);
      if (tracks.count(t.id) && tracks[t.id].ball) ball.push_back(t.nis);
    }
  }
  if (m.has_truth) m.measurement = measurement_stats(run);
  m.nis_all = nis_stats(all);
  m.nis_ball = nis_stats(ball);
  m.table = evaluator.report(true);
  m.lives = track_lives(run);
  std::vector<double> rot, pos;
  for (const FrameRecord& f : run.frames) {
    if (f.camera_rotation_error_rad) rot.push_back(*f.camera_rotation_error_rad * 1e3);
    if (f.camera_position_error_m) pos.push_back(*f.camera_position_error_m);
  }
  const auto quantile = [](std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5)))];
  };
  m.camera_pose.frames = static_cast<int>(rot.size());
  m.camera_pose.rotation_median_mrad = quantile(rot, 0.5);
  m.camera_pose.rotation_p95_mrad = quantile(rot, 0.95);
  m.camera_pose.rotation_max_mrad = quantile(rot, 1.0);
  m.camera_pose.position_median_m = quantile(pos, 0.5);
  m.camera_pose.position_max_m = quantile(pos, 1.0);
  return m;
}

std::string describe(const te::TrackEvent& e) {
  std::string s = te::to_string(e.kind);
  if (!e.detail.empty()) s += " " + e.detail;
  if (e.kind == te::TrackEventKind::kRejected) {
    char b[96];
    std::snprintf(b, sizeof b, " (value %.4g, limit %.4g)", e.value, e.limit);
    s += b;
  } else if (e.kind == te::TrackEventKind::kLost ||
             (e.kind == te::TrackEventKind::kRemoved && (e.detail == "timeout" || e.detail == "lost"))) {
    char b[64];
    std::snprintf(b, sizeof b, " after %.2f s without update", e.value);
    if (e.value > 0.0) s += b;
  }
  return s;
}

std::vector<TrackLife> track_lives(const RunResult& run) {
  std::map<std::uint32_t, TrackLife> lives;
  for (const te::TrackEvent& e : run.events) {
    TrackLife& l = lives[e.id];
    if (l.events.empty()) {
      l.id = e.id;
      l.created = e.stamp;
    }
    l.events.push_back(e);
    if (e.kind == te::TrackEventKind::kConfirmed) l.confirmed = true;
  }
  std::vector<TrackLife> out;
  for (auto& [id, l] : lives) {
    // What ended it: the first rejection or loss, else its removal; a track still held at the end is open.
    for (const te::TrackEvent& e : l.events) {
      if (e.kind == te::TrackEventKind::kRejected || e.kind == te::TrackEventKind::kLost) {
        l.end = describe(e);
        break;
      }
    }
    if (l.end.empty()) {
      for (const te::TrackEvent& e : l.events)
        if (e.kind == te::TrackEventKind::kRemoved) l.end = describe(e);
    }
    if (l.end.empty()) l.end = "open at the end of the data";
    out.push_back(std::move(l));
  }
  return out;
}

void write_tracks_csv(std::ostream& out, const RunResult& run) {
  out << dataset::kTrackCsvHeader << "\n";
  for (const FrameRecord& f : run.frames) {
    for (const te::TrackOutput& t : f.tracks) {
      dataset::TrackCsvRow r;
      r.stamp = f.stamp;
      r.id = t.id;
      r.phase = static_cast<std::uint8_t>(t.phase);
      r.measurements = t.measurements;
      for (int i = 0; i < 3; ++i) r.p[i] = t.estimate.state[i], r.v[i] = t.estimate.state[3 + i];
      if (t.impact)
        r.impact = dataset::TrackCsvImpact{t.impact->stamp, t.impact->point.x(), t.impact->point.y(),
                                           std::sqrt(std::max(0.0, t.impact->covariance(0, 0))),
                                           std::sqrt(std::max(0.0, t.impact->covariance(1, 1)))};
      r.nis = t.nis;
      r.confidence = t.confidence;
      r.segment = t.segment;
      r.motion = t.motion == te::TrackMotion::kRolling ? 1 : 0;
      r.drag_coefficient = t.drag_coefficient;
      r.drag_coefficient_sigma = t.drag_coefficient_sigma;
      out << dataset::track_csv_line(r) << "\n";
    }
  }
}

std::string metrics_json(const Metrics& m, const RunResult& run) {
  std::ostringstream o;
  const TimeNs t0 = run.frames.empty() ? 0 : run.frames.front().stamp;
  o << "{\n  \"dataset\": " << quoted(run.info.root) << ",\n  \"name\": " << quoted(run.info.name)
    << ",\n  \"has_truth\": " << (m.has_truth ? "true" : "false")
    << ",\n  \"match_radius_m\": " << num(m.match_radius_m) << ",\n  \"flights\": [";
  for (std::size_t i = 0; i < m.flights.size(); ++i) {
    const FlightMetrics& f = m.flights[i];
    const FlightResult& r = f.result;
    o << (i ? ",\n" : "\n") << "    {\"ball\": " << r.ball << ", \"kick_s\": " << num(to_seconds(r.kick - t0))
      << ", \"landed\": " << (r.landing != 0 ? "true" : "false")
      << ", \"landing_s\": " << (r.landing != 0 ? num(to_seconds(r.landing - t0)) : "null")
      << ", \"true_landing_m\": "
      << (r.landing != 0 ? "[" + num(r.true_landing.x()) + ", " + num(r.true_landing.y()) + "]" : "null")
      << ",\n     \"track_found\": " << (r.track_id ? "true" : "false")
      << ", \"track_id\": " << (r.track_id ? std::to_string(*r.track_id) : "null")
      << ", \"frames_to_track\": " << (r.track_id ? std::to_string(r.frames_to_confirm) : "null")
      << ", \"first_detection_frame\": "
      << (f.first_detection_frame > 0 ? std::to_string(f.first_detection_frame) : "null")
      << ", \"frames_from_first_detection\": "
      << (f.frames_from_detection >= 0 ? std::to_string(f.frames_from_detection) : "null")
      << ",\n     \"landing_error_m\": {\"at_10_frames\": " << num(r.error_at_10_frames)
      << ", \"at_20_frames\": " << num(r.error_at_20_frames)
      << ", \"last_frame\": " << num(r.error_last_frame) << "},\n     \"false_tracks\": [";
    for (std::size_t k = 0; k < r.false_tracks.size(); ++k) o << (k ? ", " : "") << r.false_tracks[k];
    o << "],\n     \"error_by_frame\": [";
    for (std::size_t k = 0; k < r.error_by_frame.size(); ++k)
      o << (k ? ", " : "") << "[" << r.error_by_frame[k].first << ", " << num(r.error_by_frame[k].second, 5)
        << "]";
    o << "]}";
  }
  o << (m.flights.empty() ? "],\n" : "\n  ],\n");
  o << "  \"false_tracks\": [";
  for (std::size_t k = 0; k < m.false_tracks.size(); ++k) o << (k ? ", " : "") << m.false_tracks[k];
  o << "],\n  \"confirmed_tracks\": [";
  for (std::size_t k = 0; k < m.confirmed_tracks.size(); ++k) {
    const TrackSummary& t = m.confirmed_tracks[k];
    o << (k ? ", " : "") << "{\"id\": " << t.id
      << ", \"first_confirmed_s\": " << num(to_seconds(t.first_confirmed - t0))
      << ", \"confirmed_updates\": " << t.confirmed_updates << ", \"ball\": " << (t.ball ? "true" : "false")
      << "}";
  }
  const DetectionStats& d = m.detection;
  o << "],\n  \"detection\": {\"frames\": " << d.frames << ", \"frames_processed\": " << d.frames_processed
    << ", \"frames_unreadable\": " << d.frames_unreadable
    << ", \"frames_with_candidates\": " << d.frames_with_candidates << ", \"candidates\": " << d.candidates
    << ", \"ball_visible_frames\": " << d.ball_visible_frames
    << ", \"ball_detected_frames\": " << d.ball_detected_frames
    << ", \"other_candidates\": " << d.other_candidates << "},\n";
  const MeasurementStats& ms = m.measurement;
  o << "  \"measurement\": {\"count\": " << ms.count
    << ", \"radius_error_mean_px\": " << num(ms.radius_error_mean_px)
    << ", \"radius_error_median_px\": " << num(ms.radius_error_median_px)
    << ", \"radius_error_mean_fraction\": " << num(ms.radius_error_mean_fraction)
    << ", \"range_error_mean_fraction\": " << num(ms.range_error_mean_fraction)
    << ", \"range_error_median_fraction\": " << num(ms.range_error_median_fraction)
    << ", \"range_normalized_mean\": " << num(ms.range_normalized_mean)
    << ", \"range_normalized_rms\": " << num(ms.range_normalized_rms)
    << ", \"bearing_error_median_mrad\": " << num(ms.bearing_error_median_mrad)
    << ", \"bearing_error_p95_mrad\": " << num(ms.bearing_error_p95_mrad) << "},\n";
  o << "  \"unreadable_images\": [";
  for (std::size_t i = 0; i < run.unreadable.size(); ++i) o << (i ? ", " : "") << quoted(run.unreadable[i]);
  o << "],\n";
  o << "  \"nis\": {\"all\": " << nis_json(m.nis_all) << ",\n          \"ball\": " << nis_json(m.nis_ball)
    << "},\n";
  const te::ManagerCounters& c = run.estimator;
  o << "  \"estimator\": {\"frames_processed\": " << c.frames_processed
    << ", \"frames_dropped_no_pose\": " << c.frames_dropped_no_pose
    << ", \"tracks_created\": " << c.tracks_created << ", \"tracks_confirmed\": " << c.tracks_confirmed
    << ", \"tracks_rejected_outside_field\": " << c.tracks_rejected_outside_field
    << ", \"tracks_rejected_static\": " << c.tracks_rejected_static
    << ", \"tracks_rejected_moves_with_camera\": " << c.tracks_rejected_moves_with_camera
    << ", \"tracks_rejected_not_ballistic\": " << c.tracks_rejected_not_ballistic
    << ", \"tracks_not_created_limit\": " << c.tracks_not_created_limit
    << ", \"tracks_evicted_budget\": " << c.tracks_evicted_budget
    << ", \"clutter_forgotten\": " << c.clutter_forgotten << ", \"tracks_merged\": " << c.tracks_merged
    << ", \"tracks_absorbed\": " << c.tracks_absorbed << ", \"tracks_lost\": " << c.tracks_lost
    << ", \"ml_fits\": " << c.ml_fits << ", \"ml_fits_unusable\": " << c.ml_fits_unusable
    << ", \"ml_unusable_solver\": " << c.ml_unusable_solver
    << ", \"ml_unusable_cost\": " << c.ml_unusable_cost
    << ", \"ml_unusable_covariance\": " << c.ml_unusable_covariance
    << ", \"ml_first_dropped\": " << c.ml_first_dropped << ", \"ekf_from_last_fit\": " << c.ekf_from_last_fit
    << ", \"ekf_updates\": " << c.ekf_updates << ", \"ekf_gated\": " << c.ekf_gated
    << ", \"segments_from_nis\": " << c.segments_from_nis
    << ", \"segments_from_bounce\": " << c.segments_from_bounce << "},\n";
  o << "  \"camera_pose_error\": {\"frames\": " << m.camera_pose.frames
    << ", \"rotation_median_mrad\": " << num(m.camera_pose.rotation_median_mrad)
    << ", \"rotation_p95_mrad\": " << num(m.camera_pose.rotation_p95_mrad)
    << ", \"rotation_max_mrad\": " << num(m.camera_pose.rotation_max_mrad)
    << ", \"position_median_m\": " << num(m.camera_pose.position_median_m)
    << ", \"position_max_m\": " << num(m.camera_pose.position_max_m) << ", \"rotation_by_frame_mrad\": [";
  {
    bool first = true;
    for (const FrameRecord& f : run.frames) {
      if (!f.camera_rotation_error_rad) continue;
      o << (first ? "" : ", ") << "[" << num(to_seconds(f.stamp - t0)) << ", "
        << num(*f.camera_rotation_error_rad * 1e3, 4) << "]";
      first = false;
    }
  }
  o << "]},\n";
  o << "  \"track_lives\": [";
  for (std::size_t k = 0; k < m.lives.size(); ++k) {
    const TrackLife& l = m.lives[k];
    o << (k ? ",\n    " : "\n    ") << "{\"id\": " << l.id
      << ", \"created_s\": " << num(to_seconds(l.created - t0))
      << ", \"confirmed\": " << (l.confirmed ? "true" : "false") << ", \"end\": " << quoted(l.end)
      << ", \"events\": [";
    for (std::size_t e = 0; e < l.events.size(); ++e) {
      const te::TrackEvent& ev = l.events[e];
      o << (e ? ", " : "") << "{\"t_s\": " << num(to_seconds(ev.stamp - t0))
        << ", \"kind\": " << quoted(te::to_string(ev.kind)) << ", \"detail\": " << quoted(ev.detail)
        << ", \"value\": " << num(ev.value) << ", \"limit\": " << num(ev.limit)
        << ", \"measurements\": " << ev.measurements << "}";
    }
    o << "]}";
  }
  o << (m.lives.empty() ? "],\n" : "\n  ],\n");
  const nav_fuser::NavDiagnostics& n = run.nav;
  o << "  \"nav_fuser\": {\"imu_fused\": " << n.imu_fused << ", \"joints_fused\": " << n.joints_fused
    << ", \"wheel_gated\": " << n.wheel_gated << ", \"rejected_out_of_order\": " << n.rejected_out_of_order
    << "}\n}\n";
  return o.str();
}

}  // namespace msl::evaluation
