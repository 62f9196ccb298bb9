// Injected sensor faults for tests and the simulator (the `faults` parameter of robot_sim and camera_driver):
// each entry is "KIND START_S DURATION_S [VALUE]", seconds on the deployment's scenario timeline (after
// time zero). A robot at a tournament sees these faults from its own hardware; the injection lets the tests
// show what the pipeline does with them.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "msl/common/time.hpp"

namespace msl {

struct FaultWindow {
  std::string kind;
  TimeNs start = 0;  ///< after time zero [ns]
  TimeNs end = 0;    ///< exclusive [ns]
  double value = 0;  ///< what the kind needs (a rate, a jump); 0 when not given
  bool contains(TimeNs t_since_zero) const { return t_since_zero >= start && t_since_zero < end; }
};

/// Parses `specs`; throws std::invalid_argument naming the entry (index and text) and what is wrong.
inline std::vector<FaultWindow> parse_fault_windows(const std::vector<std::string>& specs,
                                                    const std::vector<std::string>& kinds) {
  std::vector<FaultWindow> out;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const auto fail = [&](const std::string& why) {
      throw std::invalid_argument("key 'faults': entry " + std::to_string(i) + " '" + specs[i] + "': " + why);
    };
    std::istringstream in(specs[i]);
    FaultWindow w;
    double start_s = 0, duration_s = 0;
    if (!(in >> w.kind >> start_s >> duration_s)) fail("expected 'KIND START_S DURATION_S [VALUE]'");
    if (std::find(kinds.begin(), kinds.end(), w.kind) == kinds.end()) {
      std::string list;
      for (const auto& k : kinds) list += (list.empty() ? "" : ", ") + k;
      fail("unknown kind '" + w.kind + "' (one of " + list + ")");
    }
    if (!(in >> w.value)) {
      if (!in.eof()) fail("VALUE is not a number");
      w.value = 0;
    }
    std::string rest;
    if (in.clear(), in >> rest) fail("unexpected '" + rest + "'");
    if (!std::isfinite(start_s) || !std::isfinite(duration_s) || !std::isfinite(w.value) || start_s < 0 ||
        duration_s <= 0 || start_s + duration_s > 1e6)
      fail("START_S must be >= 0 and DURATION_S > 0 (finite seconds)");
    w.start = from_seconds(start_s);
    w.end = from_seconds(start_s + duration_s);
    out.push_back(w);
  }
  return out;
}

/// The entries as one log line ("a; b").
inline std::string fault_list(const std::vector<std::string>& specs) {
  std::string list;
  for (const auto& f : specs) list += (list.empty() ? "" : "; ") + f;
  return list;
}

/// The first window of `kind` holding `t_since_zero`, or null.
inline const FaultWindow* active_fault(const std::vector<FaultWindow>& faults, const std::string& kind,
                                       TimeNs t_since_zero) {
  for (const auto& f : faults)
    if (f.kind == kind && f.contains(t_since_zero)) return &f;
  return nullptr;
}

}  // namespace msl
