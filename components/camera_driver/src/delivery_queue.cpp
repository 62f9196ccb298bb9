#include "msl/camera_driver/delivery_queue.hpp"

#include <algorithm>
#include <utility>

namespace msl::camera_driver {

const std::vector<std::string>& delivery_fault_kinds() {
  static const std::vector<std::string> kinds{"duplicate", "reorder", "burst", "rate"};
  return kinds;
}

DeliveryQueue::DeliveryQueue(std::vector<FaultWindow> faults, TimeNs time_zero)
    : faults_(std::move(faults)), time_zero_(time_zero) {}

void DeliveryQueue::insert(Item item) {
  const auto at = std::upper_bound(items_.begin(), items_.end(), item.due,
                                   [](TimeNs due, const Item& i) { return due < i.due; });
  items_.insert(at, std::move(item));
}

void DeliveryQueue::push(Frame frame, TimeNs due) {
  const TimeNs t = frame.stamp - time_zero_;
  if (const FaultWindow* rate = active_fault(faults_, "rate", t)) {
    const double fps = rate->value > 0 ? rate->value : 10.0;
    // 0.9: a frame a little early (stamp jitter) still counts as the next one at the lower rate.
    if (last_rate_kept_ && static_cast<double>(frame.stamp - *last_rate_kept_) < 0.9e9 / fps) {
      ++counters_.withheld;
      return;
    }
    last_rate_kept_ = frame.stamp;
  } else {
    last_rate_kept_.reset();
  }
  if (const FaultWindow* burst = active_fault(faults_, "burst", t)) {
    if (burst != burst_window_) burst_window_ = burst, burst_index_ = 0;
    const double fps = burst->value > 0 ? burst->value : 120.0;
    due = std::max(due, time_zero_ + burst->end + from_seconds(static_cast<double>(burst_index_++) / fps));
    ++counters_.burst_held;
  }
  // In order: a frame never overtakes the one before it (a driver's FIFO), burst or not.
  due = std::max(due, last_in_order_due_);
  if (const FaultWindow* reorder = active_fault(faults_, "reorder", t);
      reorder && reorder_parity_++ % 2 == 0) {
    ++counters_.reordered;
    insert(Item{due + from_seconds(reorder->value > 0 ? reorder->value : 0.05), std::move(frame)});
    return;
  }
  last_in_order_due_ = due;
  if (active_fault(faults_, "duplicate", t)) {
    ++counters_.duplicated;
    insert(Item{due, frame});  // cv::Mat copies share the pixels: the same image twice
  }
  insert(Item{due, std::move(frame)});
}

std::optional<TimeNs> DeliveryQueue::next_due() const {
  if (items_.empty()) return std::nullopt;
  return items_.front().due;
}

bool DeliveryQueue::pop_due(TimeNs now, Frame* out) {
  if (items_.empty() || items_.front().due > now) return false;
  *out = std::move(items_.front().frame);
  items_.pop_front();
  return true;
}

}  // namespace msl::camera_driver
