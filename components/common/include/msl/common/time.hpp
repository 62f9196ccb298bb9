// Time as integer nanoseconds on one clock (any epoch): sensor time, never read from a clock in core code.
#pragma once

#include <cmath>
#include <cstdint>

namespace msl {

/// A point in time or a duration, integer nanoseconds.
using TimeNs = std::int64_t;

constexpr TimeNs kNsPerSecond = 1'000'000'000;

/// Seconds (double) of a duration in ns.
constexpr double to_seconds(TimeNs t) { return static_cast<double>(t) * 1e-9; }

/// Nearest ns of a duration in seconds.
inline TimeNs from_seconds(double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); }

}  // namespace msl
