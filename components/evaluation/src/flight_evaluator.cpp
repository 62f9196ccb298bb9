#include "msl/evaluation/flight_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace msl::evaluation {

namespace {

int periods_since(TimeNs kick, TimeNs stamp, TimeNs period) {
  return std::max(
      1, static_cast<int>(std::lround(static_cast<double>(stamp - kick) / static_cast<double>(period))));
}

}  // namespace

int first_detection_frame(const std::vector<std::pair<TimeNs, bool>>& frames, const FlightResult& flight,
                          TimeNs frame_period) {
  int n = 0;
  for (const auto& [stamp, detected] : frames) {
    if (stamp <= flight.kick) continue;
    n = frame_period > 0 ? periods_since(flight.kick, stamp, frame_period) : n + 1;
    if (flight.landing != 0 && stamp > flight.landing) break;
    if (detected) return n;
  }
  return -1;
}

void FlightEvaluator::add_truth(const TruthSample& s, int ball) {
  if (ball < 0) return;
  if (balls_.size() <= static_cast<std::size_t>(ball)) balls_.resize(static_cast<std::size_t>(ball) + 1);
  Ball& b = balls_[static_cast<std::size_t>(ball)];
  std::deque<TruthSample>& truth = b.truth;
  std::vector<Flight>& flights = b.flights;
  if (!truth.empty() && s.stamp <= truth.back().stamp) return;
  const bool was_flying = !truth.empty() && truth.back().in_flight;
  if (!b.first_stamp) b.first_stamp = s.stamp;
  truth.push_back(s);
  while (truth.size() > 2 && truth.front().stamp < s.stamp - kTruthKept) truth.pop_front();
  if (s.in_flight && !was_flying) {
    Flight f;
    f.result.ball = ball;
    f.result.kick = s.stamp;
    flights.push_back(f);
    return;
  }
  if (flights.empty() || !flights.back().open) return;
  Flight& f = flights.back();
  f.max_height_m = std::max(f.max_height_m, s.position.z());
  // The flight ends at the first floor contact (ball centre down to its radius); bounces after it do not
  // count. Sparse truth (50 Hz on /sim/ball_truth) can step over the contact: a vertical speed that turned
  // from falling to rising near the floor is a bounce between two samples.
  const TruthSample& prev = truth[truth.size() - 2];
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

std::optional<TruthSample> FlightEvaluator::truth_at(TimeNs t, int ball) const {
  if (ball < 0 || static_cast<std::size_t>(ball) >= balls_.size()) return std::nullopt;
  const std::deque<TruthSample>& truth = balls_[static_cast<std::size_t>(ball)].truth;
  auto it = std::lower_bound(truth.begin(), truth.end(), t,
                             [](const TruthSample& s, TimeNs v) { return s.stamp < v; });
  if (it == truth.end() || it == truth.begin()) return std::nullopt;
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
  // The open flights of every ball, from the frame after the kick (one stamped at the kick instant shows
  // the ball where it rested).
  struct Active {
    Flight* flight;
    std::optional<TruthSample> truth;
  };
  std::vector<Active> active;
  for (std::size_t b = 0; b < balls_.size(); ++b) {
    auto& flights = balls_[b].flights;
    if (flights.empty() || !flights.back().open || stamp <= flights.back().result.kick) continue;
    Flight& f = flights.back();
    // The camera frame nearest in time: the keeper's frame n and another robot's a few ms later are both n.
    f.frames = frame_period_ > 0 ? periods_since(f.result.kick, stamp, frame_period_) : f.frames + 1;
    active.push_back({&flights.back(), truth_at(stamp, static_cast<int>(b))});
  }
  if (active.empty()) return;
  for (const TrackSample& t : tracks) {
    if (!t.confirmed) continue;
    bool known_ball = std::find(ball_tracks_.begin(), ball_tracks_.end(), t.id) != ball_tracks_.end();
    // A new track near a ball in flight without one follows that ball.
    for (Active& a : active) {
      Flight& f = *a.flight;
      if (known_ball || f.result.track_id || !a.truth ||
          (t.position - a.truth->position).norm() >= match_radius_m_)
        continue;
      f.result.track_id = t.id;
      f.result.frames_to_confirm = f.frames;
      f.result.confirmed_stamp = stamp;
      ball_tracks_.push_back(t.id);
      known_ball = true;
      // A track confirmed before it came within the radius (one camera's range from the radius is poor at
      // first) was this ball's all along, not a false track of any flight.
      for (Ball& ball : balls_)
        for (Flight& other : ball.flights) {
          auto& ids = other.result.false_tracks;
          ids.erase(std::remove(ids.begin(), ids.end(), t.id), ids.end());
        }
    }
    for (Active& a : active) {
      Flight& f = *a.flight;
      if (f.result.track_id == t.id) {
        if (!t.has_impact) continue;
        f.last_prediction = t.impact;
        f.predictions.emplace_back(f.frames, t.impact);
        // The newest prediction up to frame N is what the robot had at frame N.
        if (f.frames <= 10) f.prediction_at_10 = t.impact;
        if (f.frames <= 20) f.prediction_at_20 = t.impact;
      } else if (!known_ball && std::find(f.result.false_tracks.begin(), f.result.false_tracks.end(), t.id) ==
                                    f.result.false_tracks.end()) {
        f.result.false_tracks.push_back(t.id);
      }
    }
  }
}

std::vector<const FlightEvaluator::Flight*> FlightEvaluator::flights_in_kick_order() const {
  std::vector<const Flight*> out;
  for (const Ball& b : balls_)
    for (const Flight& f : b.flights) out.push_back(&f);
  std::stable_sort(out.begin(), out.end(),
                   [](const Flight* a, const Flight* b) { return a->result.kick < b->result.kick; });
  return out;
}

std::vector<FlightResult> FlightEvaluator::results(bool include_open) const {
  std::vector<FlightResult> out;
  for (const Flight* f : flights_in_kick_order())
    if (!f->open || include_open) out.push_back(f->result);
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
      "flight  ball  kick [s]  track  frames-to-track  true landing (x, y) [m]  "
      "error@10f  error@20f  error@last [m]  false tracks\n";
  int n = 0;
  TimeNs t0 = 0;
  bool have_t0 = false;
  for (const Ball& b : balls_)
    if (b.first_stamp && (!have_t0 || *b.first_stamp < t0)) t0 = *b.first_stamp, have_t0 = true;
  for (const Flight* fp : flights_in_kick_order()) {
    const Flight& f = *fp;
    if (f.open && !include_open) continue;
    const FlightResult& r = f.result;
    char line[256];
    std::snprintf(line, sizeof line, "%6d  %4d  %8.2f  %5s  %15d  %s  %9s  %9s  %14s  %zu\n", ++n, r.ball,
                  to_seconds(r.kick - t0),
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
