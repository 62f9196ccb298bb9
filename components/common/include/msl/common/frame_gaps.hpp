// Frames missing from a camera stream, seen downstream from the stamps alone: dropped by the camera or a
// relay, or overwritten in a full DDS history while the reader was starved of CPU. DDS-free, header-only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <optional>

#include "msl/common/time.hpp"

namespace msl {

class FrameGapCounter {
 public:
  /// The frames missing right before `stamp`: a gap of more than 1.5 frame periods, the period being the
  /// shortest of the last 32 intervals (so a stream that settles at a lower rate stops counting). 0 for the
  /// first stamp, a repeat or an older stamp (those are counted where they are dropped).
  std::uint64_t add(TimeNs stamp) {
    if (!last_ || stamp <= *last_) {
      if (!last_) last_ = stamp;
      return 0;
    }
    const TimeNs interval = stamp - *last_;
    last_ = stamp;
    std::uint64_t missing = 0;
    if (!intervals_.empty()) {
      const TimeNs period = *std::min_element(intervals_.begin(), intervals_.end());
      if (interval * 2 > period * 3)
        missing = static_cast<std::uint64_t>(
                      std::llround(static_cast<double>(interval) / static_cast<double>(period))) -
                  1;
    }
    // Intervals under 1 ms are no frame period (a burst of the same exposure); 10 s is a restart.
    if (interval >= 1'000'000 && interval < 10 * kNsPerSecond) {
      intervals_.push_back(interval);
      if (intervals_.size() > 32) intervals_.pop_front();
    }
    if (interval >= 10 * kNsPerSecond) missing = 0;
    missed_ += missing;
    return missing;
  }
  std::uint64_t missed() const { return missed_; }

 private:
  std::optional<TimeNs> last_;
  std::deque<TimeNs> intervals_;
  std::uint64_t missed_ = 0;
};

}  // namespace msl
