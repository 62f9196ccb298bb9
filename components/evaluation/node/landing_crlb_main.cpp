// msl_landing_crlb SCENARIO|DATASET_DIR|TEAM_DIR [--frames N] [--centre-sigma PX] [--radius-sigma PX]
//                  [--known-cd] [--cd CD] [--pose-sigma-m M] [--pose-sigma-rad R]
// Prints, per kick of a scenario, the Cramer-Rao bound of the landing point predicted from the first N
// frames after the kick (true trajectory, true camera poses, the scenario's physics as the motion model;
// the drag coefficient unknown with the estimator's prior, as the estimator has it, unless --known-cd).
// A dataset folder (DATASET.md with ball0 and robot0 truth) gives the same bound for its first flight: the
// true camera from robot0, the kicker joint and cam0's mount, the frames of cam0; its drag coefficient is
// --cd. A team folder (team.yaml) gives each robot's bound alone, then the team's from every robot's frames
// up to N camera periods after the kick; --pose-sigma-* put an unknown pose error, constant over the flight,
// on every robot. The end-to-end tests compare the live estimator with 2x this bound. Exit 0, 1 bad scenario,
// 2 bad usage.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <vector>

#include <cstdlib>
#include <exception>
#include <string>
#include <utility>

#include "msl/dataset/team.hpp"
#include "msl/evaluation/landing_crlb.hpp"
#include "msl/evaluation/offline_run.hpp"
#include "msl/scene/scene.hpp"

namespace {

const char* kUsage =
    "usage: msl_landing_crlb SCENARIO.yaml|DATASET_DIR [--frames N] [--centre-sigma PX] [--radius-sigma PX]\n"
    "                        [--known-cd] [--cd CD]\n"
    "  --frames        frames after the kick the bound uses (default 10)\n"
    "  --centre-sigma  pixel noise of the circle centre (default 0.1 px: the detector's measured error)\n"
    "  --radius-sigma  pixel noise of the circle radius (default 0.1 px)\n"
    "  --known-cd      the bound with the drag coefficient known (default: unknown, with the estimator's "
    "prior)\n"
    "  --cd            a dataset's true drag coefficient (default 0.3; a scenario gives its own)\n"
    "  --pose-sigma-m  a dataset's robots' world position error, per axis, unknown and constant over the\n"
    "                  flight [m] (default 0); --pose-sigma-rad the same about the vertical [rad]\n"
    "A team folder (team.yaml, DATASET.md) gives each robot's bound alone, then the team's.\n";

bool parse_number(const char* s, double* out) {
  char* end = nullptr;
  *out = std::strtod(s, &end);
  return end != s && *end == '\0';
}

namespace te = msl::trajectory_estimator;
namespace ev = msl::evaluation;
namespace sc = msl::scene;

te::EstimatorParams bound_params(double cd, bool known_cd) {
  te::EstimatorParams params;  // the measurement model of the estimator, the true physics as its motion model
  params.motion_model = cd > 0 ? te::MotionModelType::kDrag : te::MotionModelType::kBallistic;
  params.physics.drag_coefficient = cd;
  params.physics.estimate_drag_coefficient = !known_cd;
  // The true noise of the frames: the pixel sigmas given, exact stamps; not the estimator's floors.
  params.measurement.radius_sigma_fraction = 0.0;
  params.measurement.stamp_sigma_s = 0.0;
  return params;
}

void print_bound(int kick, double kick_s, int after, const std::optional<ev::LandingCrlb>& bound,
                 std::size_t seen, bool known_cd) {
  if (!bound) {
    std::printf("kick %d at %.3f s: %d frames after the kick, %zu with the ball in view: no bound\n", kick,
                kick_s, after, seen);
    return;
  }
  std::printf(
      "kick %d at %.3f s: %d frames after the kick, %d measurements, landing (%.2f, %.2f) m, CRLB landing "
      "sigma "
      "%.4f m (x %.4f, y %.4f), Cd sigma %.4f%s\ncrlb_landing_sigma_m %d %.6f\n",
      kick, kick_s, after, bound->measurements, bound->landing.x(), bound->landing.y(),
      bound->landing_sigma_m, std::sqrt(bound->landing_covariance(0, 0)),
      std::sqrt(bound->landing_covariance(1, 1)), bound->drag_coefficient_sigma,
      known_cd ? " (Cd known)" : "", kick, bound->landing_sigma_m);
}

// One robot's frames of a dataset's first flight: the true camera (robot0 truth, the kicker joint, cam0's
// mount) and the true ball (on the team clock: robot stamps less the clock offset), up to `frames` after
// the kick.
struct RobotFrames {
  msl::geometry::PinholeCamera camera;
  std::vector<ev::CrlbFrame> seen;
  int after = 0;  // frames of this robot after the kick
};

RobotFrames robot_frames(const std::string& root, const std::vector<ev::BallTruth>& ball, msl::TimeNs offset,
                         msl::TimeNs kick, int frames, double ball_radius_m, int robot, bool by_period) {
  namespace fs = std::filesystem;
  const ev::DatasetInfo info = ev::load_dataset_info(root);
  const auto truth = ev::load_robot_truth(root);
  const auto kicker = ev::load_kicker_samples(root);
  if (truth.size() < 2 || kicker.size() < 2 || !info.T_kicker_camera)
    throw std::runtime_error(root + ": needs robot0 truth, joints0 and cam0's T_BS");
  RobotFrames out{ev::pinhole_camera(info.camera), {}, 0};
  const double period_s = 1.0 / info.camera_rate_hz;
  std::ifstream csv(fs::path(root) / "cam0/data.csv");
  std::string line;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#') continue;
    const msl::TimeNs t_robot = std::stoll(line.substr(0, line.find(','))), t = t_robot - offset;
    if (t <= kick) continue;
    // A team's frames are camera periods; one robot's are its frames (as FlightEvaluator counts each).
    if ((by_period ? std::max(1L, std::lround(msl::to_seconds(t - kick) / period_s)) : out.after + 1) >
        frames)
      break;
    ++out.after;
    const auto b = ev::interpolate_truth(ball, t);
    const auto pose = ev::true_camera_pose(info, truth, kicker, t_robot);
    if (!b || !pose) continue;
    const auto proj = sc::project_sphere(out.camera, pose->inverse().transform(b->position), ball_radius_m);
    if (!proj || !out.camera.in_image(proj->outline_centre_px, proj->outline_radius_px)) continue;
    out.seen.push_back(
        {t, *pose, proj->outline_centre_px.x(), proj->outline_centre_px.y(), proj->outline_radius_px, robot});
  }
  return out;
}

// The bound of a dataset's first flight (ball0 truth); a team folder's with every robot's frames, after each
// robot's alone. Each robot's pose error: pose_sigma_m / pose_sigma_rad, constant over the flight.
int dataset_bound(const std::string& root, int frames, double centre_sigma, double radius_sigma,
                  bool known_cd, double cd, double pose_sigma_m, double pose_sigma_rad) {
  msl::dataset::TeamLayout layout;
  try {
    layout = msl::dataset::read_team(root);
  } catch (const msl::dataset::DatasetError& e) {
    throw std::runtime_error(e.what());
  }
  const auto ball = ev::load_ball_truth(layout.truth_root);
  if (ball.size() < 2) throw std::runtime_error(layout.truth_root + ": needs ball0 truth");
  const te::EstimatorParams params = bound_params(cd, known_cd);
  const double r = params.physics.ball_radius_m;
  std::optional<msl::TimeNs> kick;
  for (const auto& b : ball)
    if (ev::ball_in_flight(b, r)) {
      kick = b.stamp;
      break;
    }
  if (!kick) throw std::runtime_error(layout.truth_root + ": the ball never flies in ball0/data.csv");
  const double kick_s = static_cast<double>(*kick - ball.front().stamp) * 1e-9;
  Eigen::Matrix3d pose_covariance = Eigen::Matrix3d::Zero();
  pose_covariance.diagonal() << pose_sigma_m * pose_sigma_m, pose_sigma_m * pose_sigma_m,
      pose_sigma_rad * pose_sigma_rad;
  std::vector<RobotFrames> robots;
  for (std::size_t i = 0; i < layout.robots.size(); ++i)
    robots.push_back(robot_frames(layout.robots[i].root, ball, layout.robots[i].clock_offset_ns, *kick,
                                  frames, r, static_cast<int>(i), layout.team));
  // The bound from the true state at the first of the frames.
  const auto bound_of = [&](const std::vector<ev::CrlbFrame>& seen,
                            const msl::geometry::PinholeCamera& camera,
                            const std::vector<Eigen::Matrix3d>& pose_covariances) {
    te::Vector6d first = te::Vector6d::Zero();
    if (!seen.empty())
      if (const auto b = ev::interpolate_truth(ball, seen.front().stamp)) first << b->position, b->velocity;
    return ev::landing_crlb(seen, first, camera, params, centre_sigma, radius_sigma, pose_covariances);
  };
  for (std::size_t i = 0; i < robots.size(); ++i) {
    std::vector<ev::CrlbFrame> alone = robots[i].seen;
    for (ev::CrlbFrame& f : alone) f.robot = 0;
    if (layout.team) std::printf("%s alone: ", layout.robots[i].name.c_str());
    print_bound(1, kick_s, robots[i].after, bound_of(alone, robots[i].camera, {pose_covariance}),
                alone.size(), known_cd);
  }
  if (!layout.team) return 0;
  // Every robot's frames in time order, each with its robot's camera.
  std::vector<ev::CrlbFrame> all;
  for (RobotFrames& rf : robots)
    for (ev::CrlbFrame f : rf.seen) {
      f.camera = &rf.camera;
      all.push_back(f);
    }
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
  const auto bound =
      bound_of(all, robots.front().camera, std::vector<Eigen::Matrix3d>(robots.size(), pose_covariance));
  std::printf("team of %zu: ", robots.size());
  print_bound(1, kick_s, frames, bound, all.size(), known_cd);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  double frames = 10, centre_sigma = 0.1, radius_sigma = 0.1, dataset_cd = 0.3, pose_sigma_m = 0.0,
         pose_sigma_rad = 0.0;
  bool known_cd = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    double* target = a == "--frames"         ? &frames
                     : a == "--centre-sigma" ? &centre_sigma
                     : a == "--radius-sigma" ? &radius_sigma
                     : a == "--cd"           ? &dataset_cd
                                             : nullptr;
    double* sigma = a == "--pose-sigma-m"     ? &pose_sigma_m
                    : a == "--pose-sigma-rad" ? &pose_sigma_rad
                                              : nullptr;
    if (target) {
      if (i + 1 >= argc || !parse_number(argv[++i], target) || !(*target > 0)) {
        std::fprintf(stderr, "msl_landing_crlb: %s needs a positive number\n%s", a.c_str(), kUsage);
        return 2;
      }
    } else if (sigma) {
      if (i + 1 >= argc || !parse_number(argv[++i], sigma) || !(*sigma >= 0)) {
        std::fprintf(stderr, "msl_landing_crlb: %s needs a number >= 0\n%s", a.c_str(), kUsage);
        return 2;
      }
    } else if (a == "--known-cd") {
      known_cd = true;
    } else if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (path.empty() && a[0] != '-') {
      path = a;
    } else {
      std::fprintf(stderr, "msl_landing_crlb: unexpected argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (path.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  if (std::filesystem::is_directory(path)) {
    try {
      return dataset_bound(path, static_cast<int>(frames), centre_sigma, radius_sigma, known_cd, dataset_cd,
                           pose_sigma_m, pose_sigma_rad);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "msl_landing_crlb: %s\n", e.what());
      return 1;
    }
  }
  try {
    const sc::SceneSimulator sim(sc::load_scenario(path));
    const sc::Scenario& s = sim.scenario();
    te::EstimatorParams params = bound_params(s.physics.drag_coefficient, known_cd);
    params.physics.gravity_mps2 = s.physics.gravity_mps2;
    params.physics.air_density_kgpm3 = s.physics.air_density_kgpm3;
    params.physics.ball_mass_kg = s.physics.ball_mass_kg;
    params.physics.ball_radius_m = s.ball.radius_m;
    // Every ball's kicks in time order: the flights' numbering of FlightEvaluator.
    std::vector<std::pair<int, sc::Kick>> kicks;
    for (int ball = 0; ball < sim.ball_count(); ++ball)
      for (const sc::Kick& kick : sim.ball_kicks(ball)) kicks.emplace_back(ball, kick);
    std::stable_sort(kicks.begin(), kicks.end(),
                     [](const auto& a, const auto& b) { return a.second.time_s < b.second.time_s; });
    int kick_number = 0;
    for (const auto& [ball, kick] : kicks) {
      ++kick_number;
      const auto kick_ns = static_cast<msl::TimeNs>(std::llround(kick.time_s * 1e9));
      std::vector<msl::evaluation::CrlbFrame> seen;
      te::Vector6d first_state = te::Vector6d::Zero();
      int after = 0;
      for (int k = 0; k < sim.frame_count() && after < static_cast<int>(frames); ++k) {
        const msl::TimeNs t = sim.frame_time(k);
        if (t <= kick_ns) continue;  // frames after the kick, as FlightEvaluator counts them
        ++after;
        const sc::BallState b = sim.ball(t, ball);
        if (b.phase != sc::BallState::Phase::kFlight || b.bounces > 0) break;
        const msl::geometry::Pose3 pose = sim.camera_pose(t);
        const auto proj =
            sc::project_sphere(sim.camera(), pose.inverse().transform(b.position_m), s.ball.radius_m);
        if (!proj) continue;
        if (seen.empty()) first_state << b.position_m, b.velocity_mps;
        seen.push_back(
            {t, pose, proj->outline_centre_px.x(), proj->outline_centre_px.y(), proj->outline_radius_px});
      }
      const auto bound =
          msl::evaluation::landing_crlb(seen, first_state, sim.camera(), params, centre_sigma, radius_sigma);
      print_bound(kick_number, kick.time_s, after, bound, seen.size(), known_cd);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msl_landing_crlb: %s\n", e.what());
    return 1;
  }
  return 0;
}
