// libFuzzer: the trajectory estimator core (TrackManager) on arbitrary frame streams, the way the node feeds
// it: camera poses into a pose history, then frames of candidates at image stamps (any stamps, NaN / inf,
// any count). The first byte picks raw streams or a lob seen from a still camera (so the ML fit, the hand-off
// and the EKF run) with fuzzed noise, gaps, stamp jitter, bad values and clutter. Every track it outputs past
// tentative has a finite state and covariance.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "fuzz_input.hpp"
#include "msl/geometry/pose.hpp"
#include "msl/trajectory_estimator/track_manager.hpp"

namespace {
namespace te = msl::trajectory_estimator;
namespace geo = msl::geometry;

void check(const te::FrameOutput& out) {
  for (const auto& t : out.tracks) {
    if (t.phase == te::TrackPhase::kTentative) continue;
    if (!(t.estimate.state.allFinite() && t.estimate.covariance.allFinite())) std::abort();
  }
}

te::BallCandidate raw_candidate(msl::fuzz::FuzzInput& in) {
  te::BallCandidate c;
  c.u_px = in.number(-100, 740);
  c.v_px = in.number(-100, 580);
  c.radius_px = in.number(-5, 80);
  c.sigma_center_px = in.number(-1, 5);
  c.sigma_radius_px = in.number(-1, 5);
  c.score = in.number(-1, 2);
  return c;
}

void raw_stream(msl::fuzz::FuzzInput& in, te::TrackManager& manager, geo::PoseHistory& poses,
                const geo::PinholeCamera& camera) {
  msl::TimeNs t = 1'000'000'000;
  for (int step = 0; step < 300 && !in.empty(); ++step) {
    const auto kind = in.take<std::uint8_t>();
    t += static_cast<msl::TimeNs>(in.take<std::int16_t>()) * 100'000;
    if (kind % 3 == 0) {
      // Braces: arguments are read left to right (parentheses leave the order to the compiler).
      const Eigen::Vector3d p{in.number(-15, 15), in.number(-10, 10), in.number(-1, 3)};
      const double yaw = in.number(-7, 7);
      const double pitch = in.number(-1, 1);
      poses.insert(t, geo::Pose3(geo::optical_rotation(yaw, pitch), p));
      continue;
    }
    std::vector<te::BallCandidate> candidates(in.take<std::uint8_t>() % 24);
    for (auto& c : candidates) c = raw_candidate(in);
    check(manager.process_frame(t, poses, camera, candidates));
  }
}

void lob(msl::fuzz::FuzzInput& in, te::TrackManager& manager, geo::PoseHistory& poses,
         const geo::PinholeCamera& camera) {
  const geo::Pose3 camera_pose(geo::optical_rotation(0.0, 0.2), Eigen::Vector3d(-10, 0, 0.5));
  const geo::Pose3 camera_from_world = camera_pose.inverse();
  const Eigen::Vector3d p{in.number(-3, 3), in.number(-2, 2), 0.11};
  const Eigen::Vector3d v{in.number(-12, -4), in.number(-2, 2), in.number(3, 9)};
  const double radius_m = 0.11;
  const msl::TimeNs frame_ns = 33'333'333;
  msl::TimeNs t = 1'000'000'000;
  for (int i = 0; i < 60; ++i) poses.insert(t + i * frame_ns / 2, camera_pose);
  for (int frame = 0; frame < 40 && !in.empty(); ++frame) {
    const msl::TimeNs stamp =
        t + frame * frame_ns + static_cast<msl::TimeNs>(in.take<std::int8_t>()) * 100'000;
    const double dt = frame * frame_ns * 1e-9;
    const Eigen::Vector3d ball = p + v * dt + Eigen::Vector3d(0, 0, -0.5 * 9.81 * dt * dt);
    std::vector<te::BallCandidate> candidates;
    const auto what = in.take<std::uint8_t>();
    const Eigen::Vector3d in_camera = camera_from_world.transform(ball);
    if (what % 8 != 0 && ball.z() > 0) {  // else: hidden this frame
      if (const auto px = camera.project(in_camera)) {
        te::BallCandidate c;
        c.u_px = px->x() + in.number(-1, 1);
        c.v_px = px->y() + in.number(-1, 1);
        c.radius_px = camera.intrinsics().fx_px * radius_m / in_camera.norm() + in.number(-0.5, 0.5);
        if (what % 8 == 1) c.u_px = in.number(-1e9, 1e9);
        candidates.push_back(c);
      }
    }
    for (int k = what / 64; k > 0; --k) candidates.push_back(raw_candidate(in));
    check(manager.process_frame(stamp, poses, camera, candidates));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  msl::fuzz::FuzzInput in(data + 1, size - 1);
  te::EstimatorParams params;
  if (data[0] & 2) params.motion_model = te::MotionModelType::kBallistic;
  te::TrackManager manager(params);
  geo::PoseHistory poses;
  const geo::PinholeCamera camera(geo::CameraIntrinsics{560, 560, 322, 238, 640, 480},
                                  geo::RadTanDistortion{-0.12, 0.03, 0.0005, -0.0003, 0});
  if (data[0] & 1) {
    lob(in, manager, poses, camera);
  } else {
    raw_stream(in, manager, poses, camera);
  }
  return 0;
}
