// libFuzzer: the parameter loader (YAML file text, then each line as a --set key=value) on arbitrary text.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "msl/common/params.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto split = text.find("\n---\n");
  double rate = 30;
  int count = 3;
  bool flag = false;
  std::string name = "x";
  std::vector<std::string> list;
  std::vector<double> vec;
  msl::params::ParameterSet p("fuzz");
  p.declare("rate_hz", &rate, "rate").range(0.1, 1000);
  p.declare("camera.count", &count, "count").range(0, 10);
  p.declare("camera.flag", &flag, "flag");
  p.declare("name", &name, "name").choices({"x", "y"});
  p.declare("topics", &list, "list");
  p.declare("mount.position", &vec, "vector");
  try {
    p.load_string(text.substr(0, split), "fuzz.yaml");
    if (split != std::string::npos) {
      std::size_t at = split + 5;
      while (at < text.size()) {
        const auto end = text.find('\n', at);
        p.apply_override(text.substr(at, end == std::string::npos ? std::string::npos : end - at));
        if (end == std::string::npos) break;
        at = end + 1;
      }
    }
    p.check_required();
  } catch (const msl::params::ParameterError&) {
  }
  return 0;
}
