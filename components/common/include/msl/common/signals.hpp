// SIGINT/SIGTERM without a global handler: the signals are blocked in every thread (create this before any
// DDS participant so Fast DDS threads inherit the mask) and one watcher thread receives them with sigwait().
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <thread>

namespace msl::runtime {

class SignalWatcher {
 public:
  SignalWatcher();
  ~SignalWatcher();
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;

  /// Clears the callback when destroyed: declare it after what the callback uses (the node), so a late signal
  /// never reaches a destroyed object.
  class Registration {
   public:
    explicit Registration(SignalWatcher* watcher) : watcher_(watcher) {}
    ~Registration() { watcher_->set_callback({}); }
    Registration(const Registration&) = delete;
    Registration& operator=(const Registration&) = delete;

   private:
    SignalWatcher* watcher_;
  };

  /// Called (on the watcher thread) at the first SIGINT or SIGTERM; a second one ends the process at once. A
  /// signal that came before the registration calls it at once, on the caller's thread.
  [[nodiscard]] Registration on_signal(std::function<void(int)> callback);
  /// The signal received, or 0: long start-up work before a node exists polls it.
  int received() const { return received_.load(); }

 private:
  void run();
  void set_callback(std::function<void(int)> callback);
  std::thread thread_;
  std::mutex mutex_;
  std::function<void(int)> callback_;
  std::atomic<int> received_{0};
  std::atomic<bool> stopping_{false};
};

/// Unblocks SIGINT/SIGTERM in a forked child before exec, so it gets default signal handling.
void unblock_termination_signals();

}  // namespace msl::runtime
