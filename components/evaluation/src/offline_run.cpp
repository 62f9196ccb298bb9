#include "msl/evaluation/offline_run.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "msl/dataset/dataset.hpp"
#include "msl/evaluation/flight_evaluator.hpp"
#include "msl/nav_fuser/nav_fuser.hpp"
#include "msl/robot_description/robot_description.hpp"
#include "msl/robot_sim/dataset.hpp"

namespace msl::evaluation {

namespace fs = std::filesystem;

geometry::PinholeCamera pinhole_camera(const camera_driver::CameraCalibration& c) {
  std::vector<double> d = c.distortion;
  d.resize(5, 0.0);
  return geometry::PinholeCamera(geometry::CameraIntrinsics{c.fx, c.fy, c.cx, c.cy, c.width, c.height},
                                 geometry::RadTanDistortion{d[0], d[1], d[2], d[3], d[4]});
}

DatasetInfo load_dataset_info(const std::string& root) {
  DatasetInfo info;
  info.root = root;
  info.name = fs::path(root).lexically_normal().filename().string();
  if (info.name.empty()) info.name = fs::path(root).lexically_normal().parent_path().filename().string();
  robot_description::DatasetSensors s;
  try {
    s = robot_description::read_dataset_sensors(root);
  } catch (const robot_description::DescriptionError& e) {
    throw DatasetError(e.what());
  }
  info.camera = camera_driver::calibration_of(s.camera);
  info.camera_rate_hz = s.camera.rate_hz;
  if (s.has_mount) info.T_kicker_camera = s.camera.T_kicker_camera;
  info.wheel_radius_m = s.wheel_radius_m;
  info.wheel_separation_m = s.wheel_separation_m;
  info.encoder_ticks_per_rev = s.encoder_ticks_per_rev;
  info.gyro_noise_density = s.gyroscope_noise_density;
  info.gyro_random_walk = s.gyroscope_random_walk;
  if (s.start) info.initial_pose = geometry::PlanarPose{s.start->x_m, s.start->y_m, s.start->theta_rad};
  if (s.scenario) info.name = *s.scenario;
  return info;
}

void apply_dataset(const DatasetInfo& info, nav_fuser::NavFuserParams* p) {
  if (info.initial_pose) {
    p->initial.x_m = info.initial_pose->x_m;
    p->initial.y_m = info.initial_pose->y_m;
    p->initial.theta_rad = info.initial_pose->theta_rad;
  }
  if (info.wheel_radius_m) p->wheels.radius_m = *info.wheel_radius_m;
  if (info.wheel_separation_m) p->wheels.separation_m = *info.wheel_separation_m;
  if (info.encoder_ticks_per_rev) p->wheels.encoder_ticks_per_rev = *info.encoder_ticks_per_rev;
  if (info.gyro_noise_density && *info.gyro_noise_density > 0)
    p->gyro.noise_density = *info.gyro_noise_density;
  if (info.gyro_random_walk) p->gyro.bias_random_walk = *info.gyro_random_walk;
  if (info.T_kicker_camera) p->camera.T_kicker_camera = *info.T_kicker_camera;
}

std::vector<BallTruth> load_ball_truth(const std::string& root, int ball) {
  std::vector<BallTruth> out;
  try {
    for (const auto& r : dataset::read_ball_truth(root, ball))
      out.push_back({r.stamp, r.position_m, r.velocity_mps});
  } catch (const dataset::DatasetError& e) {
    throw DatasetError(e.what());
  }
  return out;
}

std::vector<RobotTruth> load_robot_truth(const std::string& root) {
  std::vector<RobotTruth> out;
  try {
    for (const auto& r : dataset::read_robot_truth(root))
      out.push_back({r.stamp, geometry::PlanarPose{r.x_m, r.y_m, r.theta_rad}});
  } catch (const dataset::DatasetError& e) {
    throw DatasetError(e.what());
  }
  return out;
}

std::vector<KickerSample> load_kicker_samples(const std::string& root) {
  std::vector<KickerSample> out;
  try {
    for (const auto& j : dataset::read_joints(root)) out.push_back({j.stamp, j.kicker_rad});
  } catch (const dataset::DatasetError& e) {
    throw DatasetError(e.what());
  }
  return out;
}

std::optional<geometry::Pose3> true_camera_pose(const DatasetInfo& info, const std::vector<RobotTruth>& robot,
                                                const std::vector<KickerSample>& kicker, TimeNs t) {
  if (robot.size() < 2 || kicker.size() < 2 || !info.T_kicker_camera) return std::nullopt;
  const auto r = std::lower_bound(robot.begin(), robot.end(), t,
                                  [](const RobotTruth& a, TimeNs v) { return a.stamp < v; });
  const auto k = std::lower_bound(kicker.begin(), kicker.end(), t,
                                  [](const KickerSample& a, TimeNs v) { return a.stamp < v; });
  if (r == robot.begin() || r == robot.end() || k == kicker.begin() || k == kicker.end()) return std::nullopt;
  const RobotTruth &r0 = *(r - 1), &r1 = *r;
  const double a = static_cast<double>(t - r0.stamp) / static_cast<double>(r1.stamp - r0.stamp);
  geometry::PlanarPose p;
  p.x_m = r0.pose.x_m + a * (r1.pose.x_m - r0.pose.x_m);
  p.y_m = r0.pose.y_m + a * (r1.pose.y_m - r0.pose.y_m);
  p.theta_rad = r0.pose.theta_rad + a * std::remainder(r1.pose.theta_rad - r0.pose.theta_rad, 2.0 * M_PI);
  const KickerSample &k0 = *(k - 1), &k1 = *k;
  const double b = static_cast<double>(t - k0.stamp) / static_cast<double>(k1.stamp - k0.stamp);
  return geometry::camera_pose_in_world(p, k0.angle_rad + b * (k1.angle_rad - k0.angle_rad),
                                        geometry::pose_from_row_major(*info.T_kicker_camera));
}

bool ball_in_flight(const BallTruth& s, double ball_radius_m) {
  const bool on_floor = s.position.z() <= ball_radius_m + 1e-3;
  return !(on_floor && std::abs(s.velocity.z()) < 1e-3);
}

std::optional<BallTruth> interpolate_truth(const std::vector<BallTruth>& truth, TimeNs t) {
  auto it = std::lower_bound(truth.begin(), truth.end(), t,
                             [](const BallTruth& s, TimeNs v) { return s.stamp < v; });
  if (it == truth.end()) return std::nullopt;
  if (it->stamp == t) return *it;
  if (it == truth.begin()) return std::nullopt;
  const BallTruth& a = *(it - 1);
  const BallTruth& b = *it;
  const double s = static_cast<double>(t - a.stamp) / static_cast<double>(b.stamp - a.stamp);
  BallTruth out;
  out.stamp = t;
  out.position = a.position + s * (b.position - a.position);
  out.velocity = a.velocity + s * (b.velocity - a.velocity);
  return out;
}

std::vector<const std::vector<BallTruth>*> ball_truths(const RunResult& run) {
  std::vector<const std::vector<BallTruth>*> out{&run.ball_truth};
  for (const auto& t : run.other_ball_truth) out.push_back(&t);
  return out;
}

RunResult run_dataset(const std::string& root, const OfflineConfig& config) {
  RunResult run;
  run.info = load_dataset_info(root);
  run.ball_radius_m = config.estimator.physics.ball_radius_m;
  const std::string truth_root = config.ball_truth_root.empty() ? root : config.ball_truth_root;
  run.ball_truth = load_ball_truth(truth_root);
  for (int b = 1; b < dataset::ball_truth_count(truth_root); ++b)
    run.other_ball_truth.push_back(load_ball_truth(truth_root, b));
  for (BallTruth& b : run.ball_truth) b.stamp += config.ball_truth_offset_ns;
  for (auto& truth : run.other_ball_truth)
    for (BallTruth& b : truth) b.stamp += config.ball_truth_offset_ns;
  run.robot_truth = load_robot_truth(root);

  robot_sim::RobotDataset sensors;
  try {
    sensors = robot_sim::load_robot_dataset(root);
  } catch (const robot_sim::DatasetError& e) {
    throw DatasetError(e.what());
  }
  run.imu_samples = sensors.imu.size();
  run.joint_samples = sensors.joints.size();

  std::unique_ptr<camera_driver::FrameSource> source;
  try {
    source = camera_driver::make_dataset_source(root);
  } catch (const std::exception& e) {
    throw DatasetError(e.what());
  }

  const geometry::PinholeCamera camera = pinhole_camera(run.info.camera);
  ball_detector::BallDetector detector(config.detector);
  if (config.detector_calibrated) detector.set_camera(camera);
  nav_fuser::NavFuser fuser(config.nav);
  trajectory_estimator::TrackManager manager(config.estimator);
  std::vector<nav_fuser::NavOutput> nav_out;
  std::size_t next_joint = 0, next_imu = 0;

  // Feeds sensor samples in stamp order until the camera history covers `stamp` (or the data ends).
  const auto feed_until = [&](TimeNs stamp) {
    for (;;) {
      const auto newest = fuser.camera_history().newest_stamp();
      if (newest && *newest >= stamp) return;
      const bool joints_left = next_joint < sensors.joints.size();
      const bool imu_left = next_imu < sensors.imu.size();
      nav_out.clear();
      if (!joints_left && !imu_left) {
        fuser.flush(&nav_out);
        return;
      }
      if (joints_left && (!imu_left || sensors.joints[next_joint].t <= sensors.imu[next_imu].t)) {
        const auto& j = sensors.joints[next_joint++];
        fuser.add_joints(nav_fuser::JointSample{j.t, j.left_wheel_rad, j.right_wheel_rad, j.kicker_rad});
      } else {
        const auto& i = sensors.imu[next_imu++];
        nav_fuser::ImuSample s;
        s.stamp = i.t;
        s.gyro_radps = i.gyro_radps;
        s.accel_mps2 = i.accel_mps2;
        fuser.add_imu(s);
      }
      fuser.process(&nav_out);
    }
  };

  std::vector<KickerSample> kicker;
  kicker.reserve(sensors.joints.size());
  for (const auto& j : sensors.joints) kicker.push_back({j.t, j.kicker_rad});

  for (;;) {
    camera_driver::Frame frame;
    const camera_driver::ReadResult r = source->read(0, &frame);
    if (r.status == camera_driver::ReadStatus::kEnd) break;
    if (r.status != camera_driver::ReadStatus::kFrame) {
      ++run.frames_unreadable;
      run.unreadable.push_back(r.message);
      if (r.status == camera_driver::ReadStatus::kDisconnected) break;
      continue;
    }
    FrameRecord rec;
    rec.stamp = frame.stamp;
    const ball_detector::DetectionResult det = detector.detect(frame.bgr);
    std::vector<trajectory_estimator::BallCandidate> candidates;
    candidates.reserve(det.candidates.size());
    for (const auto& c : det.candidates) {
      candidates.push_back({c.u, c.v, c.radius, c.centre_sigma, c.radius_sigma, c.score});
      rec.candidates.push_back({c.u, c.v, c.radius, c.score, false, -1, c.centre_sigma, c.radius_sigma});
    }
    feed_until(frame.stamp);
    const auto pose = fuser.camera_history().lookup(frame.stamp);
    if (pose) rec.camera_position = pose->translation;
    rec.camera_pose = pose;
    if (pose) {
      if (const auto truth = true_camera_pose(run.info, run.robot_truth, kicker, frame.stamp)) {
        rec.camera_rotation_error_rad =
            Eigen::AngleAxisd((truth->rotation.conjugate() * pose->rotation).normalized()).angle();
        rec.camera_position_error_m = (truth->translation - pose->translation).norm();
      }
    }
    for (int ball = 0; pose && ball <= static_cast<int>(run.other_ball_truth.size()); ++ball) {
      const auto& truth =
          ball == 0 ? run.ball_truth : run.other_ball_truth[static_cast<std::size_t>(ball - 1)];
      const auto b = interpolate_truth(truth, frame.stamp);
      if (!b) continue;
      const Eigen::Vector3d pc = pose->inverse().transform(b->position);
      const auto px = camera.project(pc, 0.05);
      if (!px) continue;
      const double radius_px = camera.intrinsics().fx_px * run.ball_radius_m / pc.z();
      if (!camera.in_image(*px, -radius_px)) continue;
      if (ball == 0) rec.true_ball_px = *px;
      for (auto& c : rec.candidates) {
        if (c.ball || !detection_on_ball((Eigen::Vector2d(c.u_px, c.v_px) - *px).norm(), radius_px,
                                         config.ball_match_px))
          continue;
        c.ball = true;
        c.ball_index = ball;
      }
    }
    const trajectory_estimator::FrameOutput out =
        manager.process_frame(frame.stamp, fuser.camera_history(), camera, candidates);
    rec.processed = out.processed;
    run.events.insert(run.events.end(), out.events.begin(), out.events.end());
    rec.tracks = out.tracks;
    run.frames.push_back(std::move(rec));
  }
  run.estimator = manager.counters();
  run.nav = fuser.diagnostics();
  return run;
}

}  // namespace msl::evaluation
