// Multi-target manager (paper section 3.1 and 3.4-3.5 glue): lifecycle of the tracks; association and the
// false-positive tests are in association.cpp and rejection.cpp.
#include "msl/trajectory_estimator/track_manager.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "msl/trajectory_estimator/chi_square.hpp"

namespace msl::trajectory_estimator {
namespace {

constexpr std::size_t kRecentKeep = 8;
constexpr std::size_t kMaxSegmentStore = 256;

}  // namespace

const char* to_string(TrackPhase phase) {
  switch (phase) {
    case TrackPhase::kTentative:
      return "tentative";
    case TrackPhase::kMl:
      return "ml";
    case TrackPhase::kEkf:
      return "ekf";
    case TrackPhase::kLost:
      return "lost";
  }
  return "unknown";
}

const char* to_string(TrackMotion motion) { return motion == TrackMotion::kAerial ? "aerial" : "rolling"; }

const char* to_string(TrackEventKind kind) {
  switch (kind) {
    case TrackEventKind::kCreated:
      return "created";
    case TrackEventKind::kConfirmed:
      return "confirmed";
    case TrackEventKind::kEkf:
      return "ekf";
    case TrackEventKind::kSegment:
      return "segment";
    case TrackEventKind::kRejected:
      return "rejected";
    case TrackEventKind::kLost:
      return "lost";
    case TrackEventKind::kRemoved:
      return "removed";
  }
  return "unknown";
}

ManagerCounters& ManagerCounters::operator+=(const ManagerCounters& o) {
  frames_processed += o.frames_processed;
  frames_dropped_no_pose += o.frames_dropped_no_pose;
  frames_dropped_out_of_order += o.frames_dropped_out_of_order;
  candidates_in += o.candidates_in;
  candidates_over_limit += o.candidates_over_limit;
  candidates_non_finite += o.candidates_non_finite;
  candidates_bad_radius += o.candidates_bad_radius;
  candidates_outside_image += o.candidates_outside_image;
  candidates_undistort_failed += o.candidates_undistort_failed;
  candidates_sigma_defaulted += o.candidates_sigma_defaulted;
  candidates_associated += o.candidates_associated;
  tracks_created += o.tracks_created;
  tracks_not_created_limit += o.tracks_not_created_limit;
  tracks_confirmed += o.tracks_confirmed;
  tracks_rejected_outside_field += o.tracks_rejected_outside_field;
  tracks_rejected_static += o.tracks_rejected_static;
  tracks_rejected_moves_with_camera += o.tracks_rejected_moves_with_camera;
  tracks_rejected_not_ballistic += o.tracks_rejected_not_ballistic;
  tracks_lost += o.tracks_lost;
  tracks_pruned += o.tracks_pruned;
  ml_fits += o.ml_fits;
  ml_fits_unusable += o.ml_fits_unusable;
  ml_unusable_solver += o.ml_unusable_solver;
  ml_unusable_cost += o.ml_unusable_cost;
  ml_unusable_covariance += o.ml_unusable_covariance;
  ml_first_dropped += o.ml_first_dropped;
  ekf_from_last_fit += o.ekf_from_last_fit;
  tracks_evicted_budget += o.tracks_evicted_budget;
  clutter_forgotten += o.clutter_forgotten;
  tracks_merged += o.tracks_merged;
  tracks_absorbed += o.tracks_absorbed;
  ekf_updates += o.ekf_updates;
  ekf_gated += o.ekf_gated;
  segments_from_nis += o.segments_from_nis;
  segments_from_bounce += o.segments_from_bounce;
  return *this;
}

TrackManager::TrackManager(const EstimatorParams& params, std::uint32_t first_id)
    : params_(params),
      drag_learning_(params.physics),
      ml_flight_(params.ml,
                 MotionModel(params.motion_model == MotionModelType::kRolling ? MotionModelType::kDrag
                                                                              : params.motion_model,
                             params.physics)),
      ml_rolling_(params.ml, MotionModel(MotionModelType::kRolling, params.physics)),
      flight_model_(ml_flight_.model()),
      rolling_model_(ml_rolling_.model()),
      association_gate_(chi_square_quantile(params.tracker.association_gate_probability, 3.0)),
      segment_nis_threshold_(chi_square_quantile(params.tracker.segment_nis_probability, 3.0)),
      nis_95_(chi_square_quantile(0.95, 3.0)),
      first_id_(first_id == 0 ? 1 : first_id),
      next_id_(first_id_) {}

std::size_t TrackManager::live_track_count() const {
  return static_cast<std::size_t>(std::count_if(
      tracks_.begin(), tracks_.end(), [](const Track& t) { return !t.is_clutter() && !t.evicted; }));
}

void TrackManager::use_drag_prior(const DragPrior& prior) {
  PhysicsParams ph = params_.physics;
  ph.drag_coefficient = std::clamp(prior.mean, ph.drag_coefficient_min, ph.drag_coefficient_max);
  ph.drag_coefficient_sigma = prior.sigma;
  ml_flight_ = MlEstimator(params_.ml, MotionModel(ml_flight_.model().type(), ph));
  flight_model_ = ml_flight_.model();
}

void TrackManager::learn_drag(const Track& t) {
  if (!t.cd_prior || !t.flight_cd || t.evicted || t.is_clutter() || !t.confirmed) return;
  const DragLearning::Outcome o = drag_learning_.add_flight(*t.flight_cd, *t.cd_prior);
  if (o == DragLearning::Outcome::kUsed || o == DragLearning::Outcome::kReset)
    use_drag_prior(drag_learning_.prior());
}

void TrackManager::reset() {
  drag_learning_.reset();
  use_drag_prior(drag_learning_.prior());
  tracks_.clear();
  next_id_ = first_id_;
  last_stamp_.reset();
  counters_ = ManagerCounters{};
}

void TrackManager::event(FrameOutput* out, TimeNs stamp, const Track& t, TrackEventKind kind,
                         std::string detail, double value, double limit) const {
  TrackEvent e;
  e.stamp = stamp;
  e.id = t.id;
  e.kind = kind;
  e.detail = std::move(detail);
  e.value = value;
  e.limit = limit;
  e.measurements = t.total_measurements;
  out->events.push_back(std::move(e));
}

FrameOutput TrackManager::process_frame(TimeNs stamp, const geometry::PoseHistory& camera_poses,
                                        const geometry::PinholeCamera& camera,
                                        const std::vector<BallCandidate>& candidates) {
  // The camera's yaw rate at the stamp (central difference over 10 ms), for the stamp-error term of R.
  double yaw_rate = 0.0;
  const TimeNs h = 5'000'000;
  const auto a = camera_poses.lookup(stamp - h), b = camera_poses.lookup(stamp + h);
  if (a && b && a->is_valid() && b->is_valid()) {
    const Eigen::AngleAxisd d((a->rotation.conjugate() * b->rotation).normalized());
    const Eigen::Vector3d w_world = a->rotation * (d.axis() * d.angle()) / to_seconds(2 * h);
    if (w_world.allFinite()) yaw_rate = w_world.z();
  }
  return process_frame(stamp, camera_poses.lookup(stamp), camera, candidates, yaw_rate);
}

FrameOutput TrackManager::process_frame(TimeNs stamp, const std::optional<geometry::Pose3>& camera_pose,
                                        const geometry::PinholeCamera& camera,
                                        const std::vector<BallCandidate>& candidates,
                                        double camera_yaw_rate_radps, const PoseBias& pose_bias) {
  FrameOutput out;
  out.stamp = stamp;
  if (last_stamp_ && stamp <= *last_stamp_) {
    out.counters.frames_dropped_out_of_order = 1;
  } else if (!camera_pose || !camera_pose->is_valid()) {
    out.counters.frames_dropped_no_pose = 1;
  } else {
    last_stamp_ = stamp;
    out.counters.frames_processed = 1;
    const Frame frame =
        measure(stamp, *camera_pose, camera, candidates, camera_yaw_rate_radps, pose_bias, &out);
    const std::vector<TrackPrediction> predictions = predict(frame, &out);
    const std::vector<int> assignment = associate(frame, predictions);
    update(frame, assignment, &out);
    merge_duplicates(stamp, &out);
    const std::vector<std::uint32_t> lost = prune(stamp, &out);
    out.tracks = outputs(stamp, lost);
    out.processed = true;
  }
  counters_ += out.counters;
  return out;
}

TrackManager::Frame TrackManager::measure(TimeNs stamp, const geometry::Pose3& camera_pose,
                                          const geometry::PinholeCamera& camera,
                                          const std::vector<BallCandidate>& candidates, double yaw_rate,
                                          const PoseBias& pose_bias, FrameOutput* out) const {
  Frame f;
  f.stamp = stamp;
  f.pose = camera_pose;
  ManagerCounters& c = out->counters;
  c.candidates_in += candidates.size();
  // Bound the work: keep the best-scored candidates.
  std::vector<std::size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  const std::size_t keep = std::min(candidates.size(), params_.tracker.max_candidates_per_frame);
  if (keep < candidates.size()) {
    const auto score = [&](std::size_t i) {
      const double s = candidates[i].score;
      return std::isfinite(s) ? s : -std::numeric_limits<double>::infinity();
    };
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep), order.end(),
                      [&](std::size_t a, std::size_t b) { return score(a) > score(b); });
    c.candidates_over_limit += candidates.size() - keep;
    order.resize(keep);
  }
  f.measurements.reserve(keep);
  for (const std::size_t i : order) {
    const MeasurementResult r =
        make_measurement(candidates[i], stamp, camera, camera_pose, params_.measurement,
                         params_.physics.ball_radius_m, yaw_rate, pose_bias);
    switch (r.status) {
      case MeasurementStatus::kOk:
        break;
      case MeasurementStatus::kNonFinite:
      case MeasurementStatus::kBadPose:
        ++c.candidates_non_finite;
        break;
      case MeasurementStatus::kBadRadius:
        ++c.candidates_bad_radius;
        break;
      case MeasurementStatus::kOutsideImage:
        ++c.candidates_outside_image;
        break;
      case MeasurementStatus::kUndistortFailed:
        ++c.candidates_undistort_failed;
        break;
    }
    if (!r.measurement) continue;
    if (r.sigma_defaulted) ++c.candidates_sigma_defaulted;
    f.measurements.push_back(*r.measurement);
  }
  return f;
}

TrackPrediction TrackManager::predict_measurement(const Track& t, std::size_t index, TimeNs stamp,
                                                  const Eigen::Vector3d& camera) const {
  const StateEstimate e = track_estimate(t, stamp);
  const Eigen::Matrix3d h = measurement_jacobian(e.state.head<3>(), camera);
  TrackPrediction p;
  p.track = index;
  p.h = measurement_function(e.state.head<3>(), camera);
  p.hph = h * e.covariance.topLeftCorner<3, 3>() * h.transpose() +
          stamp_covariance(e.state.head<3>(), e.state.tail<3>(), camera, params_.measurement.stamp_sigma_s);
  return p;
}

std::vector<TrackPrediction> TrackManager::predict(const Frame& frame, FrameOutput* out) {
  std::vector<TrackPrediction> predictions;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    if (t.is_clutter() || t.phase == TrackPhase::kLost) continue;
    if (t.phase == TrackPhase::kEkf) maybe_bounce(t, frame.stamp, out);
    if (!t.ekf && !t.ml && !t.pending) continue;  // unfitted: gated on its recent measurements instead
    const TrackPrediction p = predict_measurement(t, i, frame.stamp, frame.pose.translation);
    if (p.h.allFinite() && p.hph.allFinite()) predictions.push_back(p);
  }
  return predictions;
}

std::vector<int> TrackManager::associate(const Frame& frame,
                                         const std::vector<TrackPrediction>& predictions) const {
  const std::vector<Measurement>& ms = frame.measurements;
  // Stage A: tracks with a fit, chi-square gate on the innovation (as the EKF's).
  std::vector<int> result = associate_predicted(predictions, ms, association_gate_);
  for (int& r : result) {
    if (r >= 0) r = static_cast<int>(predictions[r].track);
  }
  // Stage B: unfitted tracks and clutter on the remaining measurements.
  std::vector<bool> predicted(tracks_.size(), false);
  for (const TrackPrediction& p : predictions) predicted[p.track] = true;
  std::vector<int> rows, cols;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (!predicted[i] && tracks_[i].phase != TrackPhase::kLost && !tracks_[i].recent.empty())
      rows.push_back(static_cast<int>(i));
  }
  for (std::size_t j = 0; j < ms.size(); ++j) {
    if (result[j] < 0) cols.push_back(static_cast<int>(j));
  }
  if (rows.empty() || cols.empty()) return result;
  Eigen::MatrixXd cost(static_cast<int>(rows.size()), static_cast<int>(cols.size()));
  const TrackerParams& tp = params_.tracker;
  for (int r = 0; r < cost.rows(); ++r) {
    const Track& t = tracks_[rows[r]];
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    const bool still = t.rejected.reason == RejectReason::kStatic && !t.segment_measurements.empty();
    if (still) {
      for (const auto& s : t.segment_measurements) point += s.point;
      point /= static_cast<double>(t.segment_measurements.size());
    }
    for (int c = 0; c < cost.cols(); ++c) {
      const Measurement& m = ms[cols[c]];
      // A track judged static keeps only what stays where it was: a ball at rest that is kicked starts its
      // own.
      cost(r, c) = still ? static_cost(point, t.segment_measurements.size(), m, tp.static_gate_pose_sigma_rad,
                                       association_gate_)
                         : unfitted_cost(t.recent, m, tp);
    }
  }
  const std::vector<int> a = assign(cost);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (a[r] >= 0) result[cols[a[r]]] = rows[r];
  }
  return result;
}

std::optional<std::size_t> TrackManager::eviction_candidate(TimeNs stamp) const {
  // The stalest track without any fit; one updated in this frame is never taken.
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_[i];
    if (t.is_clutter() || t.evicted || t.phase != TrackPhase::kTentative || t.pending || t.ml) continue;
    if (t.last_update >= stamp) continue;
    if (!best || t.last_update < tracks_[*best].last_update ||
        (t.last_update == tracks_[*best].last_update &&
         t.total_measurements < tracks_[*best].total_measurements))
      best = i;
  }
  return best;
}

void TrackManager::update(const Frame& frame, const std::vector<int>& assignment, FrameOutput* out) {
  const std::size_t existing = tracks_.size();
  // Associated measurements first, so that a track updated in this frame is never taken for a stale one.
  for (std::size_t j = 0; j < assignment.size(); ++j) {
    if (assignment[j] >= 0 && static_cast<std::size_t>(assignment[j]) < existing) {
      ++out->counters.candidates_associated;
      update_track(tracks_[assignment[j]], frame.measurements[j], frame, out);
    }
  }
  for (std::size_t j = 0; j < assignment.size(); ++j) {
    const Measurement& m = frame.measurements[j];
    if (assignment[j] >= 0 && static_cast<std::size_t>(assignment[j]) < existing) continue;
    if (live_track_count() >= params_.tracker.max_tracks) {
      // The budget never keeps a new candidate (a ball just kicked) out: the stalest unfitted track goes.
      const auto victim = eviction_candidate(frame.stamp);
      if (!victim) {
        ++out->counters.tracks_not_created_limit;
        continue;
      }
      tracks_[*victim].evicted = true;
      ++out->counters.tracks_evicted_budget;
      event(out, frame.stamp, tracks_[*victim], TrackEventKind::kRemoved, "budget");
    }
    Track t;
    t.id = next_id_++;
    t.model = flight_model_;
    t.created = m.stamp;
    t.last_update = m.stamp;
    t.total_measurements = 1;
    t.segment_measurements.push_back(m);
    t.recent.push_back(m);
    t.segment_start_camera = frame.pose;
    ++out->counters.tracks_created;
    event(out, frame.stamp, t, TrackEventKind::kCreated);
    tracks_.push_back(std::move(t));
  }
}

void TrackManager::update_track(Track& t, const Measurement& m, const Frame& frame, FrameOutput* out) {
  t.last_update = m.stamp;
  ++t.total_measurements;
  t.recent.push_back(m);
  while (t.recent.size() > kRecentKeep) t.recent.pop_front();
  if (t.is_clutter()) return;  // absorbs its own candidates so they do not respawn
  if (t.phase == TrackPhase::kTentative || t.phase == TrackPhase::kMl) {
    if (t.segment_measurements.empty()) t.segment_start_camera = frame.pose;
    if (static_cast<int>(t.segment_measurements.size()) < params_.ml.max_measurements) {
      t.segment_measurements.push_back(m);
    }
    try_ml(t, frame, out);
    return;
  }
  if (t.phase == TrackPhase::kEkf && t.ekf) {
    const EkfUpdateResult r = ekf_update(t, m, out);
    if (t.segment_measurements.size() < kMaxSegmentStore) t.segment_measurements.push_back(m);
    t.consecutive_high_nis = r.nis > segment_nis_threshold_ ? t.consecutive_high_nis + 1 : 0;
    if (t.consecutive_high_nis >= params_.tracker.segment_nis_count) {
      new_segment_from_recent(t, params_.tracker.segment_nis_count, frame.pose, frame.stamp, "nis", out);
      ++out->counters.segments_from_nis;
    }
  }
}

void TrackManager::new_segment_from_recent(Track& t, int count, const geometry::Pose3& pose, TimeNs stamp,
                                           const char* why, FrameOutput* out) {
  ++t.segment;
  t.phase = TrackPhase::kTentative;
  t.motion = TrackMotion::kAerial;
  t.model = flight_model_;
  t.ekf.reset();
  t.ml.reset();
  t.pending.reset();
  t.ml_failures = 0;
  t.consecutive_high_nis = 0;
  t.recent_nis.clear();
  t.cd_prior.reset();  // a new kick: the flight before it is not learned from
  t.flight_cd.reset();
  t.segment_measurements.clear();
  const std::size_t n = std::min<std::size_t>(t.recent.size(), static_cast<std::size_t>(std::max(1, count)));
  for (std::size_t i = t.recent.size() - n; i < t.recent.size(); ++i)
    t.segment_measurements.push_back(t.recent[i]);
  t.segment_start_camera = pose;
  event(out, stamp, t, TrackEventKind::kSegment, why);
}

void TrackManager::reject(Track& t, const Rejection& r, TimeNs stamp, FrameOutput* out) {
  t.rejected = r;
  t.ekf.reset();
  t.pending.reset();
  t.cd_prior.reset();
  t.flight_cd.reset();
  switch (r.reason) {
    case RejectReason::kOutsideField:
      ++out->counters.tracks_rejected_outside_field;
      break;
    case RejectReason::kStatic:
      ++out->counters.tracks_rejected_static;
      break;
    case RejectReason::kMovesWithCamera:
      ++out->counters.tracks_rejected_moves_with_camera;
      break;
    case RejectReason::kNotBallistic:
      ++out->counters.tracks_rejected_not_ballistic;
      break;
    case RejectReason::kNone:
      break;
  }
  event(out, stamp, t, TrackEventKind::kRejected, to_string(r.reason), r.value, r.limit);
}

void TrackManager::try_ml(Track& t, const Frame& frame, FrameOutput* out) {
  ManagerCounters& c = out->counters;
  const int min_n = std::max(3, params_.ml.min_measurements);
  if (static_cast<int>(t.segment_measurements.size()) < min_n) return;
  if (t.phase == TrackPhase::kTentative && !t.ml && !t.pending) {
    const Rejection r =
        reject_unfitted(t.segment_measurements, frame.pose, t.segment_start_camera, params_.tracker);
    if (r) {
      reject(t, r, frame.stamp, out);
      return;
    }
    if (r.wait) return;
  }
  const bool rolling = t.motion == TrackMotion::kRolling;
  const MlEstimator& ml = rolling ? ml_rolling_ : ml_flight_;
  const auto fit = [&](const std::vector<Measurement>& ms) {
    std::optional<Vector6d> guess;
    std::optional<double> cd;
    const std::optional<MlResult>& from = t.ml ? t.ml : t.pending;
    if (from && from->estimate.stamp == ms.front().stamp) {
      guess = from->estimate.state;
      cd = from->flight.drag_coefficient();
    }
    ++c.ml_fits;
    return ml.fit(ms, ms.front().stamp, guess, cd);
  };
  MlResult r = fit(t.segment_measurements);
  bool now_rolling = rolling;
  const auto consistent = [](const MlResult& x) {
    return x.verdict.solver_usable && x.verdict.cost_consistent;
  };
  if (!r.verdict.usable() && !rolling && t.phase == TrackPhase::kTentative && !consistent(r)) {
    // Retry without the first measurement once (the kick instant, or a clutter frame picked up at the start).
    if (static_cast<int>(t.segment_measurements.size()) > min_n) {
      const std::vector<Measurement> rest(t.segment_measurements.begin() + 1, t.segment_measurements.end());
      MlResult r2 = fit(rest);
      if (consistent(r2)) {
        t.segment_measurements = rest;
        ++c.ml_first_dropped;
        r = r2;
      }
    }
    if (!consistent(r)) {
      // Not a flight: maybe a ball on the floor (or a static / non-ballistic object, judged below). A flight
      // that fits but is not yet observed well enough (sigma limits) waits for more frames instead: a rolling
      // fit has fewer unknowns and would pass first, on a far ball in the air.
      ++c.ml_fits;
      MlResult rr = ml_rolling_.fit(t.segment_measurements, t.segment_measurements.front().stamp);
      if (rr.verdict.usable()) {
        r = rr;
        now_rolling = true;
      }
    }
  }
  const int n = static_cast<int>(t.segment_measurements.size());
  if (!r.verdict.usable()) {
    ++c.ml_fits_unusable;
    const std::string why = r.verdict.failure();
    if (why == "solver") ++c.ml_unusable_solver;
    if (why == "cost") ++c.ml_unusable_cost;
    if (why == "covariance") ++c.ml_unusable_covariance;
    if (consistent(r)) {
      // Consistent but not yet observed well enough (a far ball): wait, predicting with this fit so the
      // track coasts through a gap instead of timing out.
      if (t.phase == TrackPhase::kTentative) t.pending = r;
      return;
    }
    ++t.ml_failures;
    if (t.phase == TrackPhase::kMl && t.ml) {
      // The refit failed (an outlier, or the model strains): the EKF takes over from the last usable fit and
      // its gate judges the newer measurements, instead of the track stalling in ml.
      if (n >= params_.ml.ekf_handoff_measurements || t.ml_failures >= params_.tracker.max_ml_failures) {
        ++c.ekf_from_last_fit;
        start_ekf(t, frame.stamp, std::string("last usable fit after ") + why, out);
      }
      return;
    }
    if (t.ml_failures >= params_.tracker.max_ml_failures) {
      reject(t,
             {RejectReason::kNotBallistic, r.normalized_cost,
              chi_square_quantile(params_.ml.cost_probability, std::max(1.0, static_cast<double>(r.dof))) /
                  std::max(1, r.dof)},
             frame.stamp, out);
    }
    return;
  }
  const MotionModel model = now_rolling
                                ? rolling_model_
                                : (flight_model_.type() == MotionModelType::kDrag
                                       ? flight_model_.with_drag_coefficient(r.flight.drag_coefficient())
                                       : flight_model_);
  const double span = to_seconds(t.segment_measurements.back().stamp - t.segment_measurements.front().stamp);
  const Rejection rej =
      reject_fitted(r.estimate, span, model, now_rolling, params_.tracker, params_.physics.ball_radius_m);
  if (rej) {
    reject(t, rej, frame.stamp, out);
    return;
  }
  t.ml = r;
  t.ml_last_stamp = t.segment_measurements.back().stamp;
  t.pending.reset();
  t.motion = now_rolling ? TrackMotion::kRolling : TrackMotion::kAerial;
  t.model = model;
  t.ml_failures = 0;
  if (t.phase == TrackPhase::kTentative) {
    t.phase = TrackPhase::kMl;
    if (!t.confirmed) {
      t.confirmed = true;
      ++c.tracks_confirmed;
    }
    event(out, frame.stamp, t, TrackEventKind::kConfirmed, now_rolling ? "rolling" : "aerial",
          r.normalized_cost);
  }
  Track& kept = now_rolling ? t : absorb_other_views(t, frame, out);
  if (static_cast<int>(kept.segment_measurements.size()) >= params_.ml.ekf_handoff_measurements)
    start_ekf(kept, frame.stamp, "fit", out);
}

TrackManager::Track& TrackManager::absorb_other_views(Track& t, const Frame& frame, FrameOutput* out) {
  // An unfitted track gates its candidates on bearings from one camera, so another robot's view of the same
  // ball starts a track of its own, and may be fitted on its own, until one fit predicts the other's views:
  // that fit takes the other track's measurements once each one is inside its gate and the joint fit stays
  // usable (the second view's early frames are what triangulates the range). The older of two fitted tracks
  // keeps its id.
  Track* keep = &t;
  for (Track& u : tracks_) {
    if (&u == keep || u.is_clutter() || u.evicted || u.segment_measurements.empty() ||
        u.motion != TrackMotion::kAerial || (u.phase != TrackPhase::kTentative && u.phase != TrackPhase::kMl))
      continue;
    const Track& fitted = *keep;
    if (fitted.segment_measurements.size() + u.segment_measurements.size() >
        static_cast<std::size_t>(params_.ml.max_measurements))
      continue;
    bool inside = true;
    for (const Measurement& m : u.segment_measurements) {
      // One frame holds one view of a ball.
      const bool same_frame =
          std::any_of(fitted.segment_measurements.begin(), fitted.segment_measurements.end(),
                      [&](const Measurement& o) { return o.stamp == m.stamp; });
      const TrackPrediction p = predict_measurement(fitted, 0, m.stamp, m.camera_position);
      const Innovation in = innovation(m.z, m.covariance, p.h, p.hph);
      if (same_frame || !(in.nis <= association_gate_)) {
        inside = false;
        break;
      }
    }
    if (!inside) continue;
    std::vector<Measurement> joint = fitted.segment_measurements;
    joint.insert(joint.end(), u.segment_measurements.begin(), u.segment_measurements.end());
    const auto by_stamp = [](const Measurement& x, const Measurement& y) { return x.stamp < y.stamp; };
    std::sort(joint.begin(), joint.end(), by_stamp);
    const TimeNs t_ref = joint.front().stamp;
    ++out->counters.ml_fits;
    MlResult r = ml_flight_.fit(joint, t_ref, track_estimate(fitted, t_ref).state,
                                fitted.ml->flight.drag_coefficient());
    if (!r.verdict.usable()) continue;
    Track& into = (u.ml && u.created < keep->created) ? u : *keep;
    Track& from = &into == &u ? *keep : u;
    into.segment_measurements = std::move(joint);
    into.ml = r;
    into.ml_last_stamp = into.segment_measurements.back().stamp;
    into.pending.reset();
    into.ml_failures = 0;
    into.phase = TrackPhase::kMl;
    into.model = flight_model_.type() == MotionModelType::kDrag
                     ? flight_model_.with_drag_coefficient(r.flight.drag_coefficient())
                     : flight_model_;
    into.total_measurements += from.total_measurements;
    into.last_update = std::max(into.last_update, from.last_update);
    std::deque<Measurement> recent = into.recent;
    recent.insert(recent.end(), from.recent.begin(), from.recent.end());
    std::sort(recent.begin(), recent.end(), by_stamp);
    while (recent.size() > kRecentKeep) recent.pop_front();
    into.recent = std::move(recent);
    from.evicted = true;
    ++out->counters.tracks_absorbed;
    event(out, frame.stamp, from, TrackEventKind::kRemoved, "absorbed by " + std::to_string(into.id),
          r.normalized_cost);
    keep = &into;
  }
  return *keep;
}

void TrackManager::start_ekf(Track& t, TimeNs stamp, const std::string& why, FrameOutput* out) {
  t.ekf.emplace(params_.ekf, t.model);
  t.ekf->initialize(t.ml->flight, t.ml_last_stamp, t.ml->pose_bias);
  t.phase = TrackPhase::kEkf;
  if (t.motion == TrackMotion::kAerial && t.ml->drag_prior.sigma > 0.0) t.cd_prior = t.ml->drag_prior;
  t.consecutive_high_nis = 0;
  event(out, stamp, t, TrackEventKind::kEkf, why);
  // Measurements after the fit's last one go through the filter (and its gate).
  for (const Measurement& m : t.segment_measurements) {
    if (m.stamp > t.ml_last_stamp) ekf_update(t, m, out);
  }
}

EkfUpdateResult TrackManager::ekf_update(Track& t, const Measurement& m, FrameOutput* out) {
  const EkfUpdateResult r = t.ekf->update(m);
  ++out->counters.ekf_updates;
  if (!r.applied) ++out->counters.ekf_gated;
  // Predictions use the track's model: keep its drag coefficient the filter's.
  if (t.model.type() == MotionModelType::kDrag)
    t.model = t.model.with_drag_coefficient(t.ekf->drag_coefficient());
  if (t.cd_prior && t.motion == TrackMotion::kAerial && t.model.estimates_drag() && r.applied)
    t.flight_cd = DragPrior{t.ekf->drag_coefficient(), t.ekf->drag_coefficient_sigma()};
  t.last_nis = r.nis;
  t.recent_nis.push_back(r.nis);
  while (t.recent_nis.size() > 10) t.recent_nis.pop_front();
  return r;
}

void TrackManager::maybe_bounce(Track& t, TimeNs stamp, FrameOutput* out) {
  if (!t.ekf || t.motion != TrackMotion::kAerial) return;
  const TimeNs last = t.ekf->last_stamp();
  if (stamp <= last) return;
  const StateEstimate now = t.ekf->estimate_at(last);
  const auto tf = t.model.time_to_floor(now.state, to_seconds(stamp - last));
  if (!tf) return;
  const TimeNs t_impact = last + from_seconds(*tf);
  const StateEstimate at = t.ekf->estimate_at(t_impact);
  const PhysicsParams& ph = params_.physics;
  Vector6d x = t.model.bounce(at.state);
  Matrix6d j = Matrix6d::Identity();
  j(2, 2) = 0.0;
  j(3, 3) = j(4, 4) = ph.bounce_tangential_retention;
  j(5, 5) = -ph.restitution;
  Matrix6d cov = j * at.covariance * j.transpose();
  const double sp = params_.tracker.bounce_position_sigma_m, sv = params_.tracker.bounce_velocity_sigma_mps;
  cov.diagonal() += (Vector6d() << sp * sp, sp * sp, 1e-4, sv * sv, sv * sv, sv * sv).finished();
  const bool rolls = std::abs(x[5]) < ph.rolling_max_vz_mps;
  FlightEstimate seed;
  seed.stamp = t_impact;
  seed.state << x, t.ekf->drag_coefficient();
  seed.covariance.setZero();
  seed.covariance.topLeftCorner<6, 6>() = cov;
  seed.covariance(6, 6) = t.ekf->flight_state().covariance(6, 6);  // the ball keeps its drag
  // The pose errors' terms go through the bounce; the drag coefficient's share joins its noise part.
  PoseBiasTerms pose_bias = t.ekf->pose_bias_at(t_impact);
  Matrix7d through = Matrix7d::Zero();
  through.topLeftCorner<6, 6>() = j;
  pose_bias.premultiply(through);
  if (rolls) {
    x[5] = 0.0;
    seed.state[5] = 0.0;
    t.motion = TrackMotion::kRolling;
    t.model = rolling_model_;
  }
  t.ekf.emplace(params_.ekf, t.model);
  t.ekf->initialize(seed, t_impact, pose_bias);
  ++t.segment;
  t.segment_measurements.clear();
  t.consecutive_high_nis = 0;
  ++out->counters.segments_from_bounce;
  event(out, stamp, t, TrackEventKind::kSegment, "bounce");
}

void TrackManager::merge_duplicates(TimeNs stamp, FrameOutput* out) {
  // Two fitted tracks on one ball (a measurement gated out of the first started the second): the one with
  // fewer measurements goes once their positions agree within the gate of their summed covariances.
  const auto fitted = [](const Track& t) {
    return !t.is_clutter() && !t.evicted && (t.phase == TrackPhase::kMl || t.phase == TrackPhase::kEkf);
  };
  std::vector<std::size_t> idx;
  std::vector<StateEstimate> est;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (!fitted(tracks_[i])) continue;
    idx.push_back(i);
    est.push_back(track_estimate(tracks_[i], stamp));
  }
  for (std::size_t p = 0; p < idx.size(); ++p) {
    const std::size_t i = idx[p];
    const StateEstimate& a = est[p];
    for (std::size_t q = p + 1; q < idx.size(); ++q) {
      const std::size_t j = idx[q];
      if (tracks_[i].evicted || tracks_[j].evicted) continue;
      const StateEstimate& b = est[q];
      const Eigen::Vector3d d = a.state.head<3>() - b.state.head<3>();
      const Eigen::Matrix3d s = a.covariance.topLeftCorner<3, 3>() + b.covariance.topLeftCorner<3, 3>();
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(s);
      if (ldlt.info() != Eigen::Success) continue;
      const double d2 = d.dot(ldlt.solve(d));
      if (!(d2 <= association_gate_)) continue;
      Track& older = tracks_[i].total_measurements >= tracks_[j].total_measurements ? tracks_[i] : tracks_[j];
      Track& younger = &older == &tracks_[i] ? tracks_[j] : tracks_[i];
      younger.evicted = true;
      ++out->counters.tracks_merged;
      event(out, stamp, younger, TrackEventKind::kRemoved, "duplicate of " + std::to_string(older.id), d2,
            association_gate_);
    }
  }
}

std::vector<std::uint32_t> TrackManager::prune(TimeNs stamp, FrameOutput* out) {
  std::vector<std::uint32_t> lost;
  const TrackerParams& tp = params_.tracker;
  std::vector<Track> keep;
  keep.reserve(tracks_.size());
  std::size_t clutter = 0;
  for (Track& t : tracks_) {
    const double age = to_seconds(stamp - t.last_update);
    bool remove = t.evicted;
    const char* why = "timeout";
    if (t.evicted) {
      why = nullptr;  // reported when evicted
    } else if (t.is_clutter()) {
      remove = age > tp.clutter_timeout_s;
    } else if (t.phase == TrackPhase::kTentative && !t.pending) {
      remove = age > tp.tentative_timeout_s;
    } else if (t.phase == TrackPhase::kLost) {
      remove = to_seconds(stamp - t.lost_since) > tp.lost_keep_s;
      why = "lost";
    } else if (age > tp.max_age_s) {
      if (t.phase == TrackPhase::kTentative) {
        remove = true;  // a pending fit that never became usable
      } else {
        t.phase = TrackPhase::kLost;
        t.lost_since = stamp;
        lost.push_back(t.id);
        ++out->counters.tracks_lost;
        event(out, stamp, t, TrackEventKind::kLost, "", age);
      }
    }
    if (remove) {
      learn_drag(t);
      ++out->counters.tracks_pruned;
      if (why != nullptr) event(out, stamp, t, TrackEventKind::kRemoved, why, age);
    } else {
      clutter += t.is_clutter() ? 1 : 0;
      keep.push_back(std::move(t));
    }
  }
  // Clutter memory is bounded: the least recently seen rejected tracks go first.
  if (clutter > tp.max_clutter) {
    std::vector<TimeNs> seen;
    for (const Track& t : keep)
      if (t.is_clutter()) seen.push_back(t.last_update);
    std::nth_element(seen.begin(), seen.begin() + static_cast<std::ptrdiff_t>(clutter - tp.max_clutter),
                     seen.end());
    const TimeNs cutoff = seen[clutter - tp.max_clutter];
    std::size_t drop = clutter - tp.max_clutter;
    std::vector<Track> kept;
    kept.reserve(keep.size());
    for (Track& t : keep) {
      if (drop > 0 && t.is_clutter() && t.last_update <= cutoff) {
        --drop;
        ++out->counters.clutter_forgotten;
        ++out->counters.tracks_pruned;
        event(out, stamp, t, TrackEventKind::kRemoved, "clutter_limit");
        continue;
      }
      kept.push_back(std::move(t));
    }
    keep = std::move(kept);
  }
  tracks_ = std::move(keep);
  return lost;
}

StateEstimate TrackManager::track_estimate(const Track& t, TimeNs stamp) const {
  if (t.ekf) return t.ekf->estimate_at(stamp);
  StateEstimate out;
  out.stamp = stamp;
  const std::optional<MlResult>& fit = t.ml ? t.ml : t.pending;
  if (fit) {
    const MotionModel model = (t.model.type() == MotionModelType::kDrag)
                                  ? t.model.with_drag_coefficient(fit->flight.drag_coefficient())
                                  : t.model;
    Eigen::Matrix<double, 6, 7> f;
    out.state = model.propagate_flight(fit->flight.state, to_seconds(stamp - fit->estimate.stamp), &f);
    out.covariance = f * fit->flight.covariance * f.transpose();
    return out;
  }
  if (!t.recent.empty()) out.state.head<3>() = t.recent.back().point;
  out.covariance = Matrix6d::Identity() * 100.0;
  return out;
}

std::vector<TrackOutput> TrackManager::outputs(TimeNs stamp,
                                               const std::vector<std::uint32_t>& lost_ids) const {
  std::vector<TrackOutput> out;
  const TrackerParams& tp = params_.tracker;
  for (const Track& t : tracks_) {
    if (t.is_clutter()) continue;
    const bool just_lost = std::find(lost_ids.begin(), lost_ids.end(), t.id) != lost_ids.end();
    if (!(t.phase == TrackPhase::kMl || t.phase == TrackPhase::kEkf ||
          (t.phase == TrackPhase::kLost && just_lost))) {
      continue;
    }
    const bool updated = t.last_update == stamp;
    TrackOutput o;
    o.id = t.id;
    o.phase = t.phase;
    o.motion = t.motion;
    o.segment = t.segment;
    o.estimate = track_estimate(t, stamp);
    o.measurements = static_cast<int>(t.segment_measurements.size());
    o.total_measurements = t.total_measurements;
    o.updated = updated;
    o.nis = (t.phase == TrackPhase::kEkf && updated) ? t.last_nis : 0.0;
    o.ml_normalized_cost = t.ml ? t.ml->normalized_cost : 0.0;
    o.initial = o.estimate;
    if (t.ekf) {
      o.drag_coefficient = t.ekf->drag_coefficient();
      o.drag_coefficient_sigma = t.ekf->drag_coefficient_sigma();
      o.initial = t.ekf->state();
    } else if (t.ml) {
      o.drag_coefficient = t.ml->flight.drag_coefficient();
      o.drag_coefficient_sigma = t.ml->flight.drag_coefficient_sigma();
      o.initial = t.ml->estimate;
    }
    std::optional<std::optional<double>> floor_time;
    if (t.motion == TrackMotion::kAerial) {
      o.impact = predict_floor_impact(o.estimate, t.model, tp.max_prediction_horizon_s);
      o.apex = predict_apex(o.estimate, t.model, tp.max_prediction_horizon_s);
      floor_time = o.impact ? std::optional<double>(to_seconds(o.impact->stamp - stamp)) : std::nullopt;
    }
    o.goal_crossing = predict_goal_crossing(o.estimate, t.model, tp.goal_x_m, tp.goal_half_width_m,
                                            tp.goal_height_m, tp.max_prediction_horizon_s, floor_time);
    const double phase_weight = t.phase == TrackPhase::kEkf ? 1.0 : (t.phase == TrackPhase::kMl ? 0.5 : 0.1);
    double nis_fraction = 1.0;
    if (!t.recent_nis.empty()) {
      const auto inside =
          std::count_if(t.recent_nis.begin(), t.recent_nis.end(), [&](double v) { return v <= nis_95_; });
      nis_fraction = static_cast<double>(inside) / static_cast<double>(t.recent_nis.size());
    } else if (t.ml && !t.ml->verdict.cost_consistent) {
      nis_fraction = 0.5;
    }
    const double count_weight = std::min(
        1.0, static_cast<double>(t.total_measurements) / std::max(1, params_.ml.ekf_handoff_measurements));
    o.confidence = phase_weight * nis_fraction * count_weight;
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace msl::trajectory_estimator
