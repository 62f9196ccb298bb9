#include "msl/evaluation/offline_team.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace msl::evaluation {

namespace te = trajectory_estimator;

TeamRunResult run_team_dataset(const std::string& root, const TeamOfflineConfig& config) {
  TeamRunResult run;
  try {
    run.layout = dataset::read_team(root);
  } catch (const dataset::DatasetError& e) {
    throw DatasetError(e.what());
  }
  team_estimator::TeamParams team = config.team;
  team.robots.clear();
  for (const dataset::TeamRobot& r : run.layout.robots) {
    OfflineConfig robot = config.robot;
    apply_dataset(load_dataset_info(r.root), &robot.nav);
    robot.ball_truth_root = run.layout.truth_root;
    robot.ball_truth_offset_ns = r.clock_offset_ns;
    run.robots.push_back(run_dataset(r.root, robot));
    team.robots.push_back({r.name, to_seconds(r.clock_offset_ns)});
  }
  const RunResult& first = run.robots.front();
  run.frame_period = from_seconds(1.0 / first.info.camera_rate_hz);

  // What each robot's estimator publishes: its processed frames, in team-clock order.
  struct Sent {
    TimeNs team_stamp;
    int robot;
    std::size_t frame;
  };
  std::vector<Sent> sent;
  for (std::size_t r = 0; r < run.robots.size(); ++r) {
    const auto& frames = run.robots[r].frames;
    for (std::size_t i = 0; i < frames.size(); ++i)
      if (frames[i].processed && frames[i].camera_pose)
        sent.push_back({frames[i].stamp - run.layout.robots[r].clock_offset_ns, static_cast<int>(r), i});
  }
  std::stable_sort(sent.begin(), sent.end(),
                   [](const Sent& a, const Sent& b) { return a.team_stamp < b.team_stamp; });

  RunResult& fused = run.team;
  fused.info = first.info;
  fused.info.name = "team";
  fused.ball_radius_m = config.team.estimator.physics.ball_radius_m;
  // The truth as read for the first robot, back on the team clock.
  fused.ball_truth = first.ball_truth;
  fused.other_ball_truth = first.other_ball_truth;
  const TimeNs first_offset = run.layout.robots.front().clock_offset_ns;
  for (BallTruth& b : fused.ball_truth) b.stamp -= first_offset;
  for (auto& truth : fused.other_ball_truth)
    for (BallTruth& b : truth) b.stamp -= first_offset;
  for (const RunResult& r : run.robots) {
    fused.frames_unreadable += r.frames_unreadable;
    fused.unreadable.insert(fused.unreadable.end(), r.unreadable.begin(), r.unreadable.end());
    fused.imu_samples += r.imu_samples;
    fused.joint_samples += r.joint_samples;
  }
  std::vector<geometry::PinholeCamera> cameras;
  for (const RunResult& r : run.robots) cameras.push_back(pinhole_camera(r.info.camera));

  team_estimator::TeamFusion fusion(team);
  std::vector<const Sent*> queued;  // accepted, in the order the fusion releases them (stamp order)
  std::size_t next_out = 0;
  const auto take = [&](const std::vector<te::FrameOutput>& outs) {
    for (const te::FrameOutput& out : outs) {
      const Sent& s = *queued.at(next_out++);
      FrameRecord rec = run.robots[static_cast<std::size_t>(s.robot)].frames[s.frame];
      rec.stamp = out.stamp;
      rec.processed = out.processed;
      rec.tracks = out.tracks;
      fused.events.insert(fused.events.end(), out.events.begin(), out.events.end());
      fused.frames.push_back(std::move(rec));
      run.frame_robot.push_back(s.robot);
    }
  };
  for (const Sent& s : sent) {
    const FrameRecord& rec = run.robots[static_cast<std::size_t>(s.robot)].frames[s.frame];
    team_estimator::TeamFrame f;
    f.robot = run.layout.robots[static_cast<std::size_t>(s.robot)].name;
    f.stamp = rec.stamp;
    f.T_world_camera = *rec.camera_pose;
    f.camera = cameras[static_cast<std::size_t>(s.robot)];
    f.pose_covariance = config.pose_covariance;
    for (const CandidateRecord& c : rec.candidates)
      f.candidates.push_back({c.u_px, c.v_px, c.radius_px, c.centre_sigma_px, c.radius_sigma_px, c.score});
    if (fusion.add(std::move(f), s.team_stamp)) queued.push_back(&s);
    take(fusion.process(s.team_stamp));
  }
  if (!sent.empty()) take(fusion.process(sent.back().team_stamp, true));
  fused.estimator = fusion.manager().counters();
  run.counters = fusion.counters();
  return run;
}

TeamMetrics compute_team_metrics(const TeamRunResult& run, double match_radius_m) {
  TeamMetrics m;
  for (const RunResult& r : run.robots) m.robots.push_back(compute_metrics(r, match_radius_m));
  m.team = compute_metrics(run.team, match_radius_m, run.frame_period);
  return m;
}

std::optional<double> error_at_frames(const FlightResult& flight, int frames) {
  std::optional<double> out;
  for (const auto& [frame, error] : flight.error_by_frame)
    if (frame <= frames) out = error;
  return out;
}

namespace {

std::string metres(const std::optional<double>& v) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", *v);
  return buf;
}

// The robot's flight of the team's: the same ball, kicked within a frame of it on the team clock.
const FlightMetrics* same_flight(const Metrics& m, const FlightResult& f, TimeNs offset, TimeNs period) {
  for (const FlightMetrics& x : m.flights)
    if (x.result.ball == f.ball && std::llabs(x.result.kick - offset - f.kick) <= period) return &x;
  return nullptr;
}

}  // namespace

std::string team_comparison(const TeamRunResult& run, const TeamMetrics& metrics) {
  std::ostringstream out;
  out << "flight  ball  kick [s]  who                 track  confirmed after  landing error at 5 / 10 / 20 "
         "frames / last [m]\n";
  const TimeNs t0 = run.team.frames.empty() ? 0 : run.team.frames.front().stamp;
  int n = 0;
  for (const FlightMetrics& team : metrics.team.flights) {
    ++n;
    const auto row = [&](const std::string& who, const FlightMetrics* f) {
      char head[96];
      std::snprintf(head, sizeof head, "%-6d  %-4d  %-8.3f  %-18s  ", n, team.result.ball,
                    to_seconds(team.result.kick - t0), who.c_str());
      out << head;
      if (!f || !f->result.track_id) {
        out << "none\n";
        return;
      }
      char line[160];
      std::snprintf(line, sizeof line, "%-5u  %-15s  %s / %s / %s / %s\n", *f->result.track_id,
                    (std::to_string(f->result.frames_to_confirm) + " frames").c_str(),
                    metres(error_at_frames(f->result, 5)).c_str(),
                    metres(f->result.error_at_10_frames).c_str(),
                    metres(f->result.error_at_20_frames).c_str(), metres(f->result.error_last_frame).c_str());
      out << line;
    };
    for (std::size_t r = 0; r < run.robots.size(); ++r)
      row(run.layout.robots[r].name + " alone",
          same_flight(metrics.robots[r], team.result, run.layout.robots[r].clock_offset_ns,
                      run.frame_period));
    row("team (fused)", &team);
  }
  if (n == 0) out << "(no flight in the ball truth)\n";
  return out.str();
}

}  // namespace msl::evaluation
