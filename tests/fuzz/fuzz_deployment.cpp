// libFuzzer: the deployment parser with variable expansion on arbitrary text (a deployment file edited on the
// field).
#include <cstddef>
#include <cstdint>
#include <string>

#include "msl/launcher/deployment.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  msl::launcher::LoadOptions options;
  options.overrides = {{"SCENARIO", "keeper_lob"}, {"domain_id", "7"}};
  options.getenv = [](const std::string& name) -> std::optional<std::string> {
    if (name == "HOME") return std::string("/home/fuzz");
    return std::nullopt;
  };
  const auto r = msl::launcher::parse_deployment(text, "fuzz.yaml", "/deploy", options);
  for (const auto& e : r.errors) (void)e.text();
  if (r.errors.empty()) (void)msl::launcher::start_order(r.deployment);
  return 0;
}
