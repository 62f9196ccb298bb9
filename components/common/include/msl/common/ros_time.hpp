// builtin_interfaces/Time <-> integer nanoseconds.
#pragma once

#include <builtin_interfaces/msg/Time.h>

#include "msl/common/time.hpp"

namespace msl::runtime {

/// ROS time of t ns (sec floors towards minus infinity, nanosec in [0, 1e9)).
builtin_interfaces::msg::Time to_ros_time(TimeNs t);
/// Nanoseconds of a ROS time.
TimeNs from_ros_time(const builtin_interfaces::msg::Time& t);

}  // namespace msl::runtime
