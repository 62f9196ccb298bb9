#include "msl/team_estimator/team_fusion.hpp"

#include <utility>

namespace msl::team_estimator {

namespace te = trajectory_estimator;

te::EstimatorParams team_estimator_params() {
  te::EstimatorParams p;
  p.ml.ekf_handoff_measurements = 20;
  p.physics.learn_drag_coefficient = true;
  return p;
}

TeamFusion::TeamFusion(TeamParams params, std::uint32_t first_track_id)
    : params_(std::move(params)), manager_(params_.estimator, first_track_id) {
  for (std::size_t i = 0; i < params_.robots.size(); ++i) {
    const RobotParams& r = params_.robots[i];
    robots_[r.name] = Robot{r, RobotStatus{r.name}, static_cast<int>(i)};
  }
}

bool TeamFusion::add(TeamFrame frame, TimeNs now) {
  ++counters_.frames_in;
  const auto robot = robots_.find(frame.robot);
  if (robot == robots_.end()) {
    ++counters_.frames_unknown_robot;
    return false;
  }
  RobotStatus& status = robot->second.status;
  if (!status.present && status.last_arrival != 0) ++counters_.robots_rejoined;
  status.present = true;
  status.last_arrival = now;
  const TimeNs stamp = frame.stamp - from_seconds(robot->second.params.clock_offset_s);
  if (released_ && stamp < *released_) {
    ++counters_.frames_late;
    return false;
  }
  queue_.emplace(stamp, std::move(frame));
  return true;
}

std::vector<te::FrameOutput> TeamFusion::process(TimeNs now, bool flush) {
  for (auto& [name, robot] : robots_) {
    RobotStatus& s = robot.status;
    if (s.present && now - s.last_arrival > from_seconds(params_.robot_timeout_s)) {
      s.present = false;
      ++counters_.robots_lost;
    }
  }
  std::vector<te::FrameOutput> out;
  const TimeNs horizon = now - from_seconds(params_.latency_s);
  while (!queue_.empty() && (flush || queue_.begin()->first <= horizon)) {
    auto node = queue_.extract(queue_.begin());
    TimeNs stamp = node.key();
    // Two robots' cameras can expose at the same instant; the manager takes strictly increasing stamps (it
    // drops a repeated frame of one camera), so the second is moved by 1 ns.
    if (released_ && stamp <= *released_) stamp = *released_ + 1;
    released_ = stamp;
    const TeamFrame& f = node.mapped();
    ++counters_.frames_released;
    Robot& robot = robots_.at(f.robot);
    ++robot.status.frames;
    const trajectory_estimator::PoseBias bias{robot.index, f.pose_covariance};
    out.push_back(manager_.process_frame(stamp, f.T_world_camera, f.camera, f.candidates,
                                         f.camera_yaw_rate_radps, bias));
  }
  return out;
}

std::vector<RobotStatus> TeamFusion::robots() const {
  std::vector<RobotStatus> out;
  for (const auto& [name, robot] : robots_) out.push_back(robot.status);
  return out;
}

}  // namespace msl::team_estimator
