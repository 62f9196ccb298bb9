// Judges published ball tracks against ground truth, flight by flight: when a track confirmed, how far its
// predicted landing point was from the true one N frames after the kick and on the last frame before impact,
// and which other tracks confirmed meanwhile (false positives). Several balls may fly at once: each has its
// own truth and flights, and a track that follows one ball is not false for another. DDS-free; used by
// msl_sim_report and msl-eval.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "msl/common/time.hpp"

namespace msl::evaluation {

/// Ground-truth ball state (world frame, ball centre) [m, m/s].
struct TruthSample {
  TimeNs stamp = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  bool in_flight = false;
};

/// One track of one /ball/tracks message.
struct TrackSample {
  std::uint32_t id = 0;
  bool confirmed = false;  ///< phase ml or ekf
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  bool has_impact = false;
  Eigen::Vector2d impact = Eigen::Vector2d::Zero();
};

/// Outcome of one flight (kick to first floor contact).
struct FlightResult {
  int ball = 0;  ///< which ball (ball0, ball1, ... of the truth)
  TimeNs kick = 0;
  TimeNs landing = 0;
  Eigen::Vector2d true_landing = Eigen::Vector2d::Zero();
  std::optional<std::uint32_t> track_id;  ///< the track that followed the ball
  int frames_to_confirm = -1;  ///< frames after the kick (stamp > kick) up to its first confirmed update
  std::optional<double>
      error_at_10_frames;  ///< landing-point error [m] of the prediction 10 frames after the kick
  std::optional<double> error_at_20_frames;
  std::optional<double> error_last_frame;   ///< of the last prediction before the true impact
  std::vector<std::uint32_t> false_tracks;  ///< other tracks confirmed during the flight, following no ball
  TimeNs confirmed_stamp = 0;               ///< image stamp of the track's first confirmed update (0: none)
  /// Landing-point error [m] of every prediction of the track, against frames since the kick (the same
  /// counting as frames_to_confirm); filled when the flight lands.
  std::vector<std::pair<int, double>> error_by_frame;
};

/// Whether a detection at distance_px from the true ball's image centre is the ball: within match_px, or half
/// the true apparent radius when that is larger. Live (msl_sim_report) and offline (msl-eval) use this rule.
inline bool detection_on_ball(double distance_px, double true_radius_px, double match_px = 6.0) {
  return distance_px <= std::max(match_px, 0.5 * true_radius_px);
}

/// Frames after the kick (stamp > kick, the counting of frames_to_confirm) up to and including the first one
/// whose candidates held the ball; -1 if none before the landing (landing 0: flight still open). `frames`:
/// (image stamp, ball detected), in stamp order. frame_period > 0: frames counted as camera periods, as
/// FlightEvaluator::count_frames_by_period.
int first_detection_frame(const std::vector<std::pair<TimeNs, bool>>& frames, const FlightResult& flight,
                          TimeNs frame_period = 0);

class FlightEvaluator {
 public:
  /// Radius around the true ball within which a confirmed track counts as the ball's [m].
  explicit FlightEvaluator(double match_radius_m = 1.0, double ball_radius_m = 0.11)
      : match_radius_m_(match_radius_m), ball_radius_m_(ball_radius_m) {}
  /// Frames after the kick counted as camera periods of this length (the nearest whole number, at least 1)
  /// instead of messages: tracks fused from several cameras come once per camera frame, several per
  /// period. 0 = messages.
  void count_frames_by_period(TimeNs period) { frame_period_ = period; }
  /// The next truth sample of ball `ball` (0, 1, ...); older or repeated stamps are ignored.
  void add_truth(const TruthSample& s, int ball = 0);
  /// One frame of tracks, stamped with the image time.
  void add_frame(TimeNs stamp, const std::vector<TrackSample>& tracks);
  /// Flights that ended (landed) so far, plus those in progress if `include_open`; every ball's, in kick
  /// order.
  std::vector<FlightResult> results(bool include_open = false) const;
  /// A human-readable table of results().
  std::string report(bool include_open = true) const;
  std::uint64_t frames() const { return frames_; }
  /// Radius a confirmed track must come within to count as the ball [m].
  double match_radius_m() const { return match_radius_m_; }
  /// True position of ball `ball` at t, linearly interpolated; none outside the truth received so far.
  std::optional<TruthSample> truth_at(TimeNs t, int ball = 0) const;

 private:
  struct Flight {
    FlightResult result;
    bool open = true;
    int frames = 0;
    std::optional<Eigen::Vector2d> last_prediction;
    std::optional<Eigen::Vector2d> prediction_at_10;
    std::optional<Eigen::Vector2d> prediction_at_20;
    std::vector<std::pair<int, Eigen::Vector2d>> predictions;  // (frames since the kick, impact point)
    double max_height_m = 0.0;
  };

  struct Ball {
    std::deque<TruthSample> truth;  // the last kTruthKept of it: a looping deployment runs for hours
    std::optional<TimeNs> first_stamp;
    std::vector<Flight> flights;
  };
  /// Every ball's flights in kick order (ties: lower ball first).
  std::vector<const Flight*> flights_in_kick_order() const;

  static constexpr TimeNs kTruthKept = 60 * kNsPerSecond;  // tracks arrive within seconds of their truth
  double match_radius_m_;
  double ball_radius_m_;
  TimeNs frame_period_ = 0;
  std::vector<Ball> balls_;
  std::vector<std::uint32_t> ball_tracks_;  // tracks that followed a ball (any ball)
  std::uint64_t frames_ = 0;
};

}  // namespace msl::evaluation
