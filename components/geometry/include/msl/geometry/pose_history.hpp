// Bounded, time-ordered buffer of stamped poses with interpolation at a query time.
// Shared by the nav fuser (writer) and the trajectory estimator (reader of camera poses at image stamps).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

#include "msl/common/time.hpp"
#include "msl/geometry/pose.hpp"

namespace msl::geometry {

/// Parameters of PoseHistory.
struct PoseHistoryParams {
  std::size_t capacity = 512;         ///< samples kept; the oldest is evicted beyond this
  double max_gap_s = 0.1;             ///< max time between the two samples bracketing a query [s]
  double max_extrapolation_s = 0.02;  ///< max distance of a query beyond the first/last sample [s]
};

/// Result of an insert.
enum class PoseInsertStatus { kAccepted, kOutOfOrder, kNonFinite };

/// Why a lookup gave no pose.
enum class PoseLookupStatus { kOk, kEmpty, kTooOld, kTooNew, kGapTooLarge };

/// Counters of inserts and their rejection reasons (diagnostics as data).
struct PoseHistoryCounters {
  std::uint64_t accepted = 0;
  std::uint64_t rejected_out_of_order = 0;  ///< stamp <= newest stamp
  std::uint64_t rejected_non_finite = 0;    ///< NaN/inf, non-unit quaternion or stamp out of range
  std::uint64_t evicted = 0;                ///< dropped because the buffer was full
};

/// A pose lookup: the pose (if any) and why not.
struct PoseLookup {
  std::optional<Pose3> pose;
  PoseLookupStatus status = PoseLookupStatus::kEmpty;
};

/// Bounded buffer of stamped poses T_world_x. Inserts must be strictly increasing in time.
class PoseHistory {
 public:
  explicit PoseHistory(const PoseHistoryParams& params = PoseHistoryParams{});

  /// Appends a pose; rejects (and counts) out-of-order or duplicate stamps and non-finite poses.
  PoseInsertStatus insert(TimeNs stamp, const Pose3& pose);

  /// Pose at stamp: linear position, slerp rotation between the bracketing samples; none if the buffer is
  /// empty, the bracketing samples are more than max_gap_s apart, or the stamp is more than
  /// max_extrapolation_s before the first / after the last sample (within it: extrapolation with the rates of
  /// the two end samples).
  std::optional<Pose3> lookup(TimeNs stamp) const { return lookup_with_status(stamp).pose; }
  /// Like lookup, with the reason when there is no pose.
  PoseLookup lookup_with_status(TimeNs stamp) const;

  std::size_t size() const { return samples_.size(); }
  bool empty() const { return samples_.empty(); }
  std::optional<TimeNs> oldest_stamp() const;
  std::optional<TimeNs> newest_stamp() const;
  const PoseHistoryCounters& counters() const { return counters_; }
  const PoseHistoryParams& params() const { return params_; }
  void clear() { samples_.clear(); }

 private:
  struct Sample {
    TimeNs stamp;
    Pose3 pose;
  };
  PoseHistoryParams params_;
  std::deque<Sample> samples_;
  PoseHistoryCounters counters_;
};

}  // namespace msl::geometry
