#include "msl/evaluation/flight_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace msl::evaluation {

int first_detection_frame(const std::vector<std::pair<TimeNs, bool>>& frames, const FlightResult& flight) {
  int n = 0;
  for (const auto& [stamp, detected] : frames) {
    if (stamp <= flight.kick) continue;
    ++n;
    if (flight.landing != 0 && stamp > flight.landing) break;
    if (detected) return n;
  }
  return -1;
}

void FlightEvaluator::add_truth(const TruthSample& s) {
  if (!truth_.empty() && s.stamp <= truth_.back().stamp) return;
  const bool was_flying = !truth_.empty() && truth_.back().in_flight;
  truth_.push_back(s);
  if (s.in_flight && !was_flying) {
    Flight f;
    f.result.kick = s.stamp;
    flights_.push_back(f);
    return;
  }
  if (flights_.empty() || !flights_.back().open) return;
  Flight& f = flights_.back();
  f.max_height_m = std::max(f.max_height_m, s.position.z());
  // The flight ends at the first floor contact (ball centre down to its radius); bounces after it do not
  // count. Sparse truth (50 Hz on /sim/ball_truth) can step over the contact: a vertical speed that turned
  // from falling to rising near the floor is a bounce between two samples.
  const TruthSample& prev = truth_[truth_.size() - 2];
  const bool high_enough = f.max_height_m > ball_radius_m_ + 0.1;
  const bool contact = s.position.z() <= ball_radius_m_ + 0.02 && s.velocity.z() <= 0.0 && high_enough;
  const bool bounced_between = high_enough && prev.velocity.z() < 0.0 && s.velocity.z() > 0.0 &&
                               prev.position.z() < ball_radius_m_ + 0.5;
  if (!contact && !bounced_between && s.in_flight) return;
  f.open = false;
  // Move the last falling sample along its own ballistic arc to where the centre is exactly one radius above
  // the floor (a sample 2 cm above it is 4 ms, 3 cm of travel, early in a lob).
  const TruthSample& fall = bounced_between ? prev : s;
  f.result.landing = fall.stamp;
  f.result.true_landing = fall.position.head<2>();
  if (contact || bounced_between) {
    const double dz = fall.position.z() - ball_radius_m_, vz = fall.velocity.z(), g = 9.81;
    const double disc = vz * vz + 2.0 * g * dz;
    if (disc >= 0.0) {
      const double tau = (vz + std::sqrt(disc)) / g;
      if (std::abs(tau) < 0.1) {
        f.result.true_landing += tau * fall.velocity.head<2>();
        f.result.landing = fall.stamp + static_cast<TimeNs>(tau * 1e9);
      }
    }
  }
  const auto error = [&](const std::optional<Eigen::Vector2d>& p) -> std::optional<double> {
    if (!p) return std::nullopt;
    return (*p - f.result.true_landing).norm();
  };
  f.result.error_last_frame = error(f.last_prediction);
  f.result.error_at_10_frames = error(f.prediction_at_10);
  f.result.error_at_20_frames = error(f.prediction_at_20);
  for (const auto& [frame, point] : f.predictions)
    f.result.error_by_frame.emplace_back(frame, (point - f.result.true_landing).norm());
}

std::optional<TruthSample> FlightEvaluator::truth_at(TimeNs t) const {
  auto it = std::lower_bound(truth_.begin(), truth_.end(), t,
                             [](const TruthSample& s, TimeNs v) { return s.stamp < v; });
  if (it == truth_.end() || it == truth_.begin()) return std::nullopt;
  const TruthSample& b = *it;
  const TruthSample& a = *(it - 1);
  const double s = static_cast<double>(t - a.stamp) / static_cast<double>(b.stamp - a.stamp);
  TruthSample out = a;
  out.stamp = t;
  out.position = a.position + s * (b.position - a.position);
  return out;
}

void FlightEvaluator::add_frame(TimeNs stamp, const std::vector<TrackSample>& tracks) {
  ++frames_;
  // Frames after the kick: one stamped at the kick instant shows the ball where it rested.
  if (flights_.empty() || !flights_.back().open || stamp <= flights_.back().result.kick) return;
  Flight& f = flights_.back();
  ++f.frames;
  const auto truth = truth_at(stamp);
  for (const TrackSample& t : tracks) {
    if (!t.confirmed) continue;
    const bool known_ball = std::find(ball_tracks_.begin(), ball_tracks_.end(), t.id) != ball_tracks_.end();
    if (!f.result.track_id && !known_ball && truth &&
        (t.position - truth->position).norm() < match_radius_m_) {
      f.result.track_id = t.id;
      f.result.frames_to_confirm = f.frames;
      f.result.confirmed_stamp = stamp;
      ball_tracks_.push_back(t.id);
    } else if (!known_ball && f.result.track_id != t.id &&
               std::find(f.result.false_tracks.begin(), f.result.false_tracks.end(), t.id) ==
                   f.result.false_tracks.end()) {
      f.result.false_tracks.push_back(t.id);
    }
    if (f.result.track_id == t.id && t.has_impact) {
      f.last_prediction = t.impact;
      f.predictions.emplace_back(f.frames, t.impact);
      // The newest prediction up to frame N is what the robot had at frame N.
      if (f.frames <= 10) f.prediction_at_10 = t.impact;
      if (f.frames <= 20) f.prediction_at_20 = t.impact;
    }
  }
}

std::vector<FlightResult> FlightEvaluator::results(bool include_open) const {
  std::vector<FlightResult> out;
  for (const Flight& f : flights_)
    if (!f.open || include_open) out.push_back(f.result);
  return out;
}

std::string FlightEvaluator::report(bool include_open) const {
  const auto metres = [](const std::optional<double>& v) {
    char buf[32];
    if (!v) return std::string("     -");
    std::snprintf(buf, sizeof buf, "%6.3f", *v);
    return std::string(buf);
  };
  std::string out =
      "flight  kick [s]  track  frames-to-track  true landing (x, y) [m]  "
      "error@10f  error@20f  error@last [m]  false tracks\n";
  int n = 0;
  const TimeNs t0 = truth_.empty() ? 0 : truth_.front().stamp;
  for (const Flight& f : flights_) {
    if (f.open && !include_open) continue;
    const FlightResult& r = f.result;
    char line[256];
    std::snprintf(line, sizeof line, "%6d  %8.2f  %5s  %15d  %s  %9s  %9s  %14s  %zu\n", ++n, to_seconds(r.kick - t0),
                  r.track_id ? std::to_string(*r.track_id).c_str() : "none", r.frames_to_confirm,
                  f.open ? "      (still in flight)" : [&] {
                    static thread_local char b[64];
                    std::snprintf(b, sizeof b, "     (%6.2f, %6.2f)    ", r.true_landing.x(), r.true_landing.y());
                    return static_cast<const char*>(b);
                  }(),
                  metres(r.error_at_10_frames).c_str(), metres(r.error_at_20_frames).c_str(),
                  metres(r.error_last_frame).c_str(), r.false_tracks.size());
    out += line;
  }
  if (n == 0) out += "(no kick in the ground truth)\n";
  return out;
}

}  // namespace msl::evaluation
