// Time as integer nanoseconds on one clock (any epoch): sensor time, never read from a clock in core code.
#pragma once

#include <cmath>
#include <cstdint>

namespace msl {

/// A point in time or a duration, integer nanoseconds.
using TimeNs = std::int64_t;

constexpr TimeNs kNsPerSecond = 1'000'000'000;

/// Every stamp a ROS 2 Time can carry (int32 seconds) lies within +-kMaxStampNs, and the difference of two
/// such stamps never overflows: inputs outside it are rejected where they enter.
constexpr TimeNs kMaxStampNs = TimeNs{1} << 61;
constexpr bool stamp_in_range(TimeNs t) { return t >= -kMaxStampNs && t <= kMaxStampNs; }

/// Seconds (double) of a duration in ns.
constexpr double to_seconds(TimeNs t) { return static_cast<double>(t) * 1e-9; }

/// Nearest ns of a duration in seconds.
inline TimeNs from_seconds(double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); }

}  // namespace msl
