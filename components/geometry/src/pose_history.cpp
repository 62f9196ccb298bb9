#include "msl/geometry/pose_history.hpp"

#include <algorithm>

namespace msl::geometry {

PoseHistory::PoseHistory(const PoseHistoryParams& params) : params_(params) {
  if (params_.capacity < 2) params_.capacity = 2;
}

PoseInsertStatus PoseHistory::insert(TimeNs stamp, const Pose3& pose) {
  if (!pose.is_valid() || !stamp_in_range(stamp)) {
    ++counters_.rejected_non_finite;
    return PoseInsertStatus::kNonFinite;
  }
  if (!samples_.empty() && stamp <= samples_.back().stamp) {
    ++counters_.rejected_out_of_order;
    return PoseInsertStatus::kOutOfOrder;
  }
  samples_.push_back({stamp, pose});
  while (samples_.size() > params_.capacity) {
    samples_.pop_front();
    ++counters_.evicted;
  }
  ++counters_.accepted;
  return PoseInsertStatus::kAccepted;
}

std::optional<TimeNs> PoseHistory::oldest_stamp() const {
  if (samples_.empty()) return std::nullopt;
  return samples_.front().stamp;
}

std::optional<TimeNs> PoseHistory::newest_stamp() const {
  if (samples_.empty()) return std::nullopt;
  return samples_.back().stamp;
}

PoseLookup PoseHistory::lookup_with_status(TimeNs stamp) const {
  PoseLookup out;
  if (samples_.empty()) return out;
  if (!stamp_in_range(stamp)) {
    out.status = stamp < 0 ? PoseLookupStatus::kTooOld : PoseLookupStatus::kTooNew;
    return out;
  }
  const TimeNs max_gap = from_seconds(params_.max_gap_s);
  const TimeNs max_extra = from_seconds(params_.max_extrapolation_s);
  const auto pose_between = [&](const Sample& a, const Sample& b) {
    const double s = static_cast<double>(stamp - a.stamp) / static_cast<double>(b.stamp - a.stamp);
    return interpolate(a.pose, b.pose, s);
  };
  if (samples_.size() == 1) {
    const TimeNs d = stamp - samples_.front().stamp;
    if (d < -max_extra) {
      out.status = PoseLookupStatus::kTooOld;
    } else if (d > max_extra) {
      out.status = PoseLookupStatus::kTooNew;
    } else {
      out.pose = samples_.front().pose;  // zero-order hold within the extrapolation tolerance
      out.status = PoseLookupStatus::kOk;
    }
    return out;
  }
  if (stamp < samples_.front().stamp) {
    if (samples_.front().stamp - stamp > max_extra || samples_[1].stamp - samples_[0].stamp > max_gap) {
      out.status = PoseLookupStatus::kTooOld;
      return out;
    }
    out.pose = pose_between(samples_[0], samples_[1]);
    out.status = PoseLookupStatus::kOk;
    return out;
  }
  if (stamp > samples_.back().stamp) {
    const Sample& b = samples_[samples_.size() - 1];
    const Sample& a = samples_[samples_.size() - 2];
    if (stamp - b.stamp > max_extra || b.stamp - a.stamp > max_gap) {
      out.status = PoseLookupStatus::kTooNew;
      return out;
    }
    out.pose = pose_between(a, b);
    out.status = PoseLookupStatus::kOk;
    return out;
  }
  // First sample with stamp >= query.
  const auto it = std::lower_bound(samples_.begin(), samples_.end(), stamp,
                                   [](const Sample& s, TimeNs t) { return s.stamp < t; });
  if (it->stamp == stamp) {
    out.pose = it->pose;
    out.status = PoseLookupStatus::kOk;
    return out;
  }
  const Sample& b = *it;
  const Sample& a = *(it - 1);
  if (b.stamp - a.stamp > max_gap) {
    out.status = PoseLookupStatus::kGapTooLarge;
    return out;
  }
  out.pose = pose_between(a, b);
  out.status = PoseLookupStatus::kOk;
  return out;
}

}  // namespace msl::geometry
