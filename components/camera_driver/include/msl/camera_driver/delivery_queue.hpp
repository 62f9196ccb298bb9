// Frames between the source and the publisher: each goes out at its due time (wall clock), in order, unless a
// delivery fault is injected (tests and the simulator; `faults` of msl_camera_driver). Fault kinds, on frame
// stamps after time zero, as a flaky USB camera or its driver delivers:
//   duplicate   every frame twice (the same stamp and image)
//   reorder     every second frame VALUE s late (default 0.05), so it goes out after the next one
//   burst       frames held until the window ends, then released at VALUE fps (default 120)
//   rate        only frames at least 1/VALUE s apart (a drop to VALUE fps, default 10); the others withheld
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "msl/camera_driver/camera_driver.hpp"
#include "msl/common/fault_windows.hpp"

namespace msl::camera_driver {

/// The kinds parse_fault_windows accepts for a camera.
const std::vector<std::string>& delivery_fault_kinds();

struct DeliveryCounters {
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  std::uint64_t burst_held = 0;
  std::uint64_t withheld = 0;  ///< frames a `rate` fault never delivers
};

class DeliveryQueue {
 public:
  DeliveryQueue(std::vector<FaultWindow> faults, TimeNs time_zero);

  /// A frame read from the source that goes out at `due` without a fault.
  void push(Frame frame, TimeNs due);
  /// When the earliest queued frame is due; none when the queue is empty.
  std::optional<TimeNs> next_due() const;
  /// Moves the earliest frame due at or before `now` into *out; false if none is.
  bool pop_due(TimeNs now, Frame* out);
  bool empty() const { return items_.empty(); }
  const DeliveryCounters& counters() const { return counters_; }

 private:
  struct Item {
    TimeNs due;
    Frame frame;
  };
  void insert(Item item);

  std::vector<FaultWindow> faults_;
  TimeNs time_zero_;
  std::deque<Item> items_;  // by due; equal dues in push order
  TimeNs last_in_order_due_ = 0;
  std::uint64_t reorder_parity_ = 0;
  const FaultWindow* burst_window_ = nullptr;
  std::uint64_t burst_index_ = 0;
  std::optional<TimeNs> last_rate_kept_;
  DeliveryCounters counters_;
};

}  // namespace msl::camera_driver
