// msl_landing_crlb SCENARIO [--frames N] [--centre-sigma PX] [--radius-sigma PX] [--known-cd]
// Prints, per kick of a scenario, the Cramer-Rao bound of the landing point predicted from the first N
// frames after the kick (true trajectory, true camera poses, the scenario's physics as the motion model;
// the drag coefficient unknown with the estimator's prior, as the estimator has it, unless --known-cd).
// The end-to-end tests compare the live estimator with 2x this bound. Exit 0, 1 bad scenario, 2 bad usage.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "msl/evaluation/landing_crlb.hpp"
#include "msl/scene/scene.hpp"

namespace {

const char* kUsage =
    "usage: msl_landing_crlb SCENARIO.yaml [--frames N] [--centre-sigma PX] [--radius-sigma PX]\n"
    "  --frames        frames after the kick the bound uses (default 10)\n"
    "  --centre-sigma  pixel noise of the circle centre (default 0.1 px: the detector's measured error)\n"
    "  --radius-sigma  pixel noise of the circle radius (default 0.1 px)\n"
    "  --known-cd      the bound with the drag coefficient known (default: unknown, with the estimator's prior)\n";

bool parse_number(const char* s, double* out) {
  char* end = nullptr;
  *out = std::strtod(s, &end);
  return end != s && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  namespace sc = msl::scene;
  namespace te = msl::trajectory_estimator;
  std::string path;
  double frames = 10, centre_sigma = 0.1, radius_sigma = 0.1;
  bool known_cd = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    double* target = a == "--frames"         ? &frames
                     : a == "--centre-sigma" ? &centre_sigma
                     : a == "--radius-sigma" ? &radius_sigma
                                             : nullptr;
    if (target) {
      if (i + 1 >= argc || !parse_number(argv[++i], target) || !(*target > 0)) {
        std::fprintf(stderr, "msl_landing_crlb: %s needs a positive number\n%s", a.c_str(), kUsage);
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
  try {
    const sc::SceneSimulator sim(sc::load_scenario(path));
    const sc::Scenario& s = sim.scenario();
    te::EstimatorParams
        params;  // the measurement model of the estimator, the true physics as its motion model
    params.motion_model =
        s.physics.drag_coefficient > 0 ? te::MotionModelType::kDrag : te::MotionModelType::kBallistic;
    params.physics.gravity_mps2 = s.physics.gravity_mps2;
    params.physics.drag_coefficient = s.physics.drag_coefficient;
    params.physics.air_density_kgpm3 = s.physics.air_density_kgpm3;
    params.physics.ball_mass_kg = s.physics.ball_mass_kg;
    params.physics.ball_radius_m = s.ball.radius_m;
    params.physics.estimate_drag_coefficient = !known_cd;  // the estimator's default: Cd unknown, with its prior
    // The true noise of the frames: the pixel sigmas given, exact stamps (the renderer's); not the estimator's
    // conservative floors.
    params.measurement.radius_sigma_fraction = 0.0;
    params.measurement.stamp_sigma_s = 0.0;
    int kick_number = 0;
    for (const sc::Kick& kick : s.kicks) {
      ++kick_number;
      const auto kick_ns = static_cast<msl::TimeNs>(std::llround(kick.time_s * 1e9));
      std::vector<msl::evaluation::CrlbFrame> seen;
      te::Vector6d first_state = te::Vector6d::Zero();
      int after = 0;
      for (int k = 0; k < sim.frame_count() && after < static_cast<int>(frames); ++k) {
        const msl::TimeNs t = sim.frame_time(k);
        if (t <= kick_ns) continue;  // frames after the kick, as FlightEvaluator counts them
        ++after;
        const sc::BallState b = sim.ball(t);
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
      if (!bound) {
        std::printf("kick %d at %.3f s: %d frames after the kick, %zu with the ball in view: no bound\n",
                    kick_number, kick.time_s, after, seen.size());
        continue;
      }
      std::printf(
          "kick %d at %.3f s: %d frames after the kick, %d measurements, landing (%.2f, %.2f) m, CRLB "
          "landing "
          "sigma %.4f m (x %.4f, y %.4f), Cd sigma %.4f%s\ncrlb_landing_sigma_m %d %.6f\n",
          kick_number, kick.time_s, after, bound->measurements, bound->landing.x(), bound->landing.y(),
          bound->landing_sigma_m, std::sqrt(bound->landing_covariance(0, 0)),
          std::sqrt(bound->landing_covariance(1, 1)), bound->drag_coefficient_sigma, known_cd ? " (Cd known)" : "",
          kick_number, bound->landing_sigma_m);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msl_landing_crlb: %s\n", e.what());
    return 1;
  }
  return 0;
}
