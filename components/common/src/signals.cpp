#include "msl/common/signals.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>

namespace msl::runtime {
namespace {
sigset_t termination_set() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}
}  // namespace

SignalWatcher::SignalWatcher() {
  const sigset_t set = termination_set();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([this] { run(); });
}

SignalWatcher::~SignalWatcher() {
  stopping_ = true;
  pthread_kill(thread_.native_handle(), SIGTERM);
  thread_.join();
}

SignalWatcher::Registration SignalWatcher::on_signal(std::function<void(int)> callback) {
  set_callback(callback);
  // A signal received before anyone listened (mid start-up) still stops the process.
  if (const int sig = received_.load(); sig != 0 && callback) callback(sig);
  return Registration(this);
}

void SignalWatcher::set_callback(std::function<void(int)> callback) {
  std::lock_guard<std::mutex> lock(mutex_);
  callback_ = std::move(callback);
}

void SignalWatcher::run() {
  const sigset_t set = termination_set();
  while (true) {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) continue;
    if (stopping_) return;
    if (received_.exchange(sig) != 0) _exit(128 + sig);  // second signal: the user insists
    std::function<void(int)> callback;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      callback = callback_;
    }
    if (callback) callback(sig);
  }
}

void unblock_termination_signals() {
  const sigset_t set = termination_set();
  pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
}

}  // namespace msl::runtime
