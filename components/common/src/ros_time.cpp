#include "msl/common/ros_time.hpp"

namespace msl::runtime {

builtin_interfaces::msg::Time to_ros_time(TimeNs t) {
  TimeNs sec = t / kNsPerSecond;
  TimeNs nsec = t % kNsPerSecond;
  if (nsec < 0) {
    nsec += kNsPerSecond;
    sec -= 1;
  }
  builtin_interfaces::msg::Time out;
  out.sec(static_cast<std::int32_t>(sec));
  out.nanosec(static_cast<std::uint32_t>(nsec));
  return out;
}

TimeNs from_ros_time(const builtin_interfaces::msg::Time& t) {
  return static_cast<TimeNs>(t.sec()) * kNsPerSecond + static_cast<TimeNs>(t.nanosec());
}

}  // namespace msl::runtime
