#include "team_params.hpp"

#include <algorithm>
#include <stdexcept>

namespace msl::team_estimator {

namespace te = trajectory_estimator;

void declare_team_params(params::ParameterSet& s, TeamNodeParams* t) {
  s.declare("robots", &t->robots, "namespaces of the robots whose /ball/observations are fused");
  s.declare("clock_offsets_s", &t->clock_offsets_s,
            "per robot: its clock minus the team clock [s]; [] = all synchronised");
  s.declare("latency_s", &t->latency_s, "frames wait this long for other robots' frames [s]").range(0, 5);
  s.declare("robot_timeout_s", &t->robot_timeout_s, "a robot silent this long is dropped from the fusion [s]")
      .range(0.01, 60);
  s.declare("world_frame", &t->world_frame, "frame id of the outputs");
  s.declare("marker_points", &t->marker_points, "points per predicted-trajectory line strip").range(2, 1000);
}

TeamParams team_params(const TeamNodeParams& t, const te::EstimatorParams& core) {
  if (t.robots.empty()) throw std::invalid_argument("key 'robots': no robot to fuse");
  if (!t.clock_offsets_s.empty() && t.clock_offsets_s.size() != t.robots.size())
    throw std::invalid_argument("key 'clock_offsets_s': " + std::to_string(t.clock_offsets_s.size()) +
                                " values for " + std::to_string(t.robots.size()) + " robots");
  TeamParams p;
  for (std::size_t i = 0; i < t.robots.size(); ++i) {
    const std::string& r = t.robots[i];
    if (r.empty() || r.front() != '/')
      throw std::invalid_argument("key 'robots': '" + r + "' is not a namespace (/robot1)");
    if (std::count(t.robots.begin(), t.robots.end(), r) > 1)
      throw std::invalid_argument("key 'robots': '" + r + "' is listed twice");
    p.robots.push_back({r, t.clock_offsets_s.empty() ? 0.0 : t.clock_offsets_s[i]});
  }
  p.latency_s = t.latency_s;
  p.robot_timeout_s = t.robot_timeout_s;
  p.estimator = core;
  return p;
}

}  // namespace msl::team_estimator
