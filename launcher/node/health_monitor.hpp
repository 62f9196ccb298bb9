// The launcher's only DDS part: listens to /diagnostics on the deployment's domain and namespace and maps
// each DiagnosticStatus to the process whose node it names.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "msl/common/node.hpp"
#include "msl/launcher/deployment.hpp"

namespace msl::launcher {

class HealthMonitor {
 public:
  /// Called on the monitor's thread for every status of a watched process (level: DiagnosticStatus.level).
  using Callback = std::function<void(std::size_t process, int level, const std::string& message)>;

  /// Throws std::runtime_error when no participant can be created.
  HealthMonitor(const Deployment& deployment, Callback callback);
  ~HealthMonitor();
  HealthMonitor(const HealthMonitor&) = delete;
  HealthMonitor& operator=(const HealthMonitor&) = delete;

 private:
  std::unique_ptr<runtime::Node> node_;
  std::map<std::string, std::size_t> names_;  ///< DiagnosticStatus.name -> process
  Callback callback_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace msl::launcher
