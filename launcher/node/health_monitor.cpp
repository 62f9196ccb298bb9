#include "health_monitor.hpp"

#include <diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h>

namespace msl::launcher {

HealthMonitor::HealthMonitor(const Deployment& d, Callback callback) : callback_(std::move(callback)) {
  for (std::size_t i = 0; i < d.processes.size(); ++i) {
    const ProcessSpec& p = d.processes[i];
    if (!p.health.enabled) continue;
    // Nodes name themselves "<namespace>/<node>"; accept the bare name too (a node run without a namespace).
    names_[qualified_name(d.ns, p.health.node)] = i;
    names_.emplace(qualified_name("", p.health.node), i);
    names_.emplace(p.health.node, i);
  }
  runtime::NodeOptions options;
  options.name = "msl_launch";
  options.ns = d.ns;
  options.domain_id = d.domain_id;
  options.transport = d.dds_profile.empty() ? "default" : "profile";
  if (d.security.enabled) {
    security::Settings s;
    s.enabled = true;
    s.keystore = d.security.keystore;
    s.strategy =
        d.security.strategy == "Enforce" ? security::Strategy::kEnforce : security::Strategy::kPermissive;
    options.security = s;
  }
  node_ = std::make_unique<runtime::Node>(options);
  node_->create_subscription<diagnostic_msgs::msg::DiagnosticArrayPubSubType>(
      topics::kDiagnostics,
      [this](const diagnostic_msgs::msg::DiagnosticArray& array, const runtime::SampleMeta&) {
        for (const auto& status : array.status())
          if (auto it = names_.find(status.name()); it != names_.end())
            callback_(it->second, status.level(), status.message());
      });
  thread_ = std::thread([this] {
    while (!stop_.load()) node_->spin_once(std::chrono::milliseconds(100));
  });
}

HealthMonitor::~HealthMonitor() {
  stop_ = true;
  node_->request_shutdown();
  if (thread_.joinable()) thread_.join();
}

}  // namespace msl::launcher
