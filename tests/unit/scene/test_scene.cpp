// Scene library: scenario loading, physics, robot motion, camera chain, renderer truth and dataset export.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "msl/scene/dataset_export.hpp"
#include "msl/scene/renderer.hpp"

namespace sc = msl::scene;

namespace {
std::string scenario_path(const std::string& name) {
  return std::string(MSL_SCENARIO_DIR) + "/" + name + ".yaml";
}
}  // namespace

TEST(Scenario, ShippedScenariosAreMslLobs) {
  for (const char* name : {"keeper_lob", "moving_lob", "distractors"}) {
    const sc::Scenario s = sc::load_scenario(scenario_path(name));
    EXPECT_EQ(s.name, name);
    ASSERT_EQ(s.kicks.size(), 1u) << name;
    const Eigen::Vector3d v = s.kicks[0].velocity_mps;
    const double elevation = std::atan2(v.z(), v.head<2>().norm()) * 180 / M_PI;
    EXPECT_GE(v.norm(), 8.6);
    EXPECT_LE(v.norm(), 9.5);
    EXPECT_GE(elevation, 17.0);
    EXPECT_LE(elevation, 46.0);
    EXPECT_LT(s.robot.initial_pose.x_m, -8.0);  // near our goal
    EXPECT_EQ(s.camera.intrinsics.width_px, 640);
    EXPECT_EQ(s.camera.intrinsics.height_px, 480);
    EXPECT_DOUBLE_EQ(s.camera.rate_hz, 30.0);
  }
  EXPECT_GE(sc::load_scenario(scenario_path("distractors")).distractors.size(), 3u);
}

TEST(Scenario, ErrorsNameFileLineAndKey) {
  try {
    sc::load_scenario_string("name: x\ncamera:\n  width_px: 640\n  focal: 3\n", "test.yaml");
    FAIL() << "unknown key accepted";
  } catch (const sc::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("test.yaml:4: key 'camera.focal': unknown key"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(sc::load_scenario_string("physics: {restitution: 1.5}\n", "t"), sc::ScenarioError);
  EXPECT_THROW(sc::load_scenario_string("kicks: [{time_s: 1}]\n", "t"), sc::ScenarioError);
  EXPECT_THROW(sc::load_scenario("/nonexistent/scenario.yaml"), sc::ScenarioError);
}

// GIVEN the side robot's scenario, which extends the keeper lob THEN it has the keeper lob's ball, kick,
// physics and robot description, and its own name, seed and robot pose; an extends loop or a missing base is
// an error naming the file and the key.
TEST(Scenario, ExtendsMergesAnotherScenario) {
  const sc::Scenario keeper = sc::load_scenario(scenario_path("keeper_lob"));
  const sc::Scenario side = sc::load_scenario(scenario_path("keeper_lob_side"));
  EXPECT_EQ(side.name, "keeper_lob_side");
  EXPECT_NE(side.seed, keeper.seed);
  ASSERT_EQ(side.kicks.size(), keeper.kicks.size());
  EXPECT_EQ(side.kicks[0].velocity_mps, keeper.kicks[0].velocity_mps);
  EXPECT_DOUBLE_EQ(side.kicks[0].time_s, keeper.kicks[0].time_s);
  EXPECT_DOUBLE_EQ(side.physics.drag_coefficient, keeper.physics.drag_coefficient);
  EXPECT_DOUBLE_EQ(side.camera.rate_hz, keeper.camera.rate_hz);
  EXPECT_DOUBLE_EQ(side.robot.initial_pose.x_m, -6.0);
  EXPECT_DOUBLE_EQ(side.robot.initial_pose.y_m, -7.5);
  EXPECT_NEAR(side.robot.initial_pose.theta_rad, 71.6 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(side.robot.path.size(), keeper.robot.path.size());

  const auto dir = std::filesystem::temp_directory_path() / "msl_scenario_extends";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a.yaml") << "extends: b.yaml\nname: a\n";
  std::ofstream(dir / "b.yaml") << "extends: a.yaml\nname: b\n";
  std::ofstream(dir / "c.yaml") << "name: c\nextends: missing.yaml\n";
  for (const auto& [file, want] :
       {std::pair<const char*, const char*>{"a.yaml", "a loop?"}, {"c.yaml", "c.yaml:2: key 'extends': "}}) {
    try {
      sc::load_scenario((dir / file).string());
      ADD_FAILURE() << file << " loaded";
    } catch (const sc::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

// Without drag the flight is the parabola of paper eq. 7; with Cd 0.25 drag at 10 m/s is 1.1-2.7 m/s^2.
TEST(BallPhysics, ParabolaDragAndBounce) {
  sc::BallSpec ball;
  sc::PhysicsSpec phys;
  phys.drag_coefficient = 0.0;
  sc::Kick kick{0.0, {0, 0, 0.11}, {6.0, 1.0, 5.0}};
  const sc::BallSimulator vacuum(ball, phys, {kick}, 2.0);
  for (double t : {0.1, 0.3737, 0.8}) {
    const auto s = vacuum.state(msl::from_seconds(t));
    EXPECT_NEAR(s.position_m.x(), 6.0 * t, 1e-6);
    EXPECT_NEAR(s.position_m.y(), 1.0 * t, 1e-6);
    EXPECT_NEAR(s.position_m.z(), 0.11 + 5.0 * t - 0.5 * 9.81 * t * t, 1e-6);
  }
  // First contact at 2 vz / g; afterwards the vertical speed is restitution times the impact speed.
  const double t_hit = 2 * 5.0 / 9.81;
  const auto after = vacuum.state(msl::from_seconds(t_hit + 0.01));
  EXPECT_EQ(after.bounces, 1);
  EXPECT_NEAR(after.velocity_mps.z(), 0.65 * 5.0 - 9.81 * 0.01, 0.02);
  EXPECT_NEAR(after.velocity_mps.x(), 0.85 * 6.0, 1e-6);

  phys.drag_coefficient = 0.25;
  const sc::BallSimulator air(ball, phys, {sc::Kick{0.0, {0, 0, 0.11}, {10.0, 0, 0.0}}}, 1.0);
  const double decel = air.drag_k_per_m() * 100.0;
  EXPECT_GT(decel, 1.1);
  EXPECT_LT(decel, 2.7);
  // Rolls to rest eventually.
  sc::PhysicsSpec roll;
  const sc::BallSimulator rolling(ball, roll, {sc::Kick{0.0, {0, 0, 0.11}, {2.0, 0, 1.0}}}, 10.0);
  EXPECT_EQ(rolling.state(msl::from_seconds(9.0)).phase, sc::BallState::Phase::kRest);
}

// A constant (v, omega) arc ends where the unicycle closed form says; wheel angles agree with the heading.
TEST(RobotMotion, ArcWheelsAndKicker) {
  sc::RobotMotionSpec spec;
  spec.initial_pose = {-9.0, 1.0, 0.3};
  spec.ramp_s = 0.0;
  spec.path = {{2.0, 0.8, 0.5}};
  spec.kicker = {{0.0, 0.0}, {1.0, 0.4}};
  const sc::RobotMotion m(spec, 3.0);
  const auto r = m.truth(msl::from_seconds(2.0));
  const double th = 0.3 + 0.5 * 2.0;
  EXPECT_NEAR(r.pose.theta_rad, th, 1e-6);
  EXPECT_NEAR(r.pose.x_m, -9.0 + 0.8 / 0.5 * (std::sin(th) - std::sin(0.3)), 1e-5);
  EXPECT_NEAR(r.pose.y_m, 1.0 - 0.8 / 0.5 * (std::cos(th) - std::cos(0.3)), 1e-5);
  EXPECT_NEAR((r.right_wheel_rad - r.left_wheel_rad) * spec.wheel_radius_m / spec.wheel_separation_m, 1.0,
              1e-6);
  EXPECT_NEAR(0.5 * (r.right_wheel_rad + r.left_wheel_rad) * spec.wheel_radius_m, 1.6, 1e-6);
  EXPECT_NEAR(m.truth(msl::from_seconds(1.5)).kicker_rad, 0.4, 1e-12);
  EXPECT_NEAR(m.truth(msl::from_seconds(0.5)).kicker_rad, 0.2, 1e-12);
  EXPECT_NEAR(m.truth(msl::from_seconds(0.5)).kicker_rate_radps, 0.6, 1e-9);
  const auto imu = m.imu(msl::from_seconds(1.0));
  EXPECT_NEAR(imu.angular_velocity_radps.z(), 0.5, 1e-12);
  EXPECT_NEAR(imu.specific_force_mps2.y(), 0.8 * 0.5, 1e-12);
  EXPECT_NEAR(imu.specific_force_mps2.z(), 9.81, 1e-12);
}

// On the optical axis a sphere's outline radius is f tan(asin(R / d)); the camera pose follows eq. 1-2.
TEST(Scene, SphereProjectionAndCameraChain) {
  const msl::geometry::PinholeCamera cam({554, 554, 320, 240, 640, 480}, {});
  const auto p = sc::project_sphere(cam, {0, 0, 4.0}, 0.11);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->outline_radius_px, 554 * std::tan(std::asin(0.11 / 4.0)), 1e-6);
  EXPECT_NEAR(p->outline_centre_px.x(), 320, 1e-9);
  EXPECT_FALSE(sc::project_sphere(cam, {0, 0, 0.05}, 0.11));

  const sc::SceneSimulator sim(sc::load_scenario(scenario_path("moving_lob")));
  const msl::TimeNs t = msl::from_seconds(1.0);
  const auto r = sim.robot(t);
  const auto pose = sim.camera_pose(t);
  const Eigen::Vector3d expected = Eigen::Vector3d(r.pose.x_m, r.pose.y_m, 0) +
                                   msl::geometry::yaw_rotation(r.pose.theta_rad + r.kicker_rad) *
                                       sim.scenario().camera.position_in_kicker_m;
  EXPECT_NEAR((pose.translation - expected).norm(), 0.0, 1e-9);
}

// Rendering is deterministic, the ball is where the truth says, and outside its outline the image is not
// orange.
TEST(Renderer, DeterministicAndTruthful) {
  const sc::SceneSimulator sim(sc::load_scenario(scenario_path("keeper_lob")));
  const sc::Renderer renderer(sim);
  int checked = 0;
  for (int k : {10, 20, 25}) {
    const auto a = renderer.render_frame(k);
    const auto b = renderer.render_frame(k);
    ASSERT_EQ(cv::norm(a.bgr, b.bgr, cv::NORM_INF), 0.0);
    const auto& ball = a.spheres[0];
    if (!ball.inside_image || ball.projection.outline_radius_px < 4) continue;
    ++checked;
    const auto& c = ball.projection.outline_centre_px;
    const cv::Vec3b centre =
        a.bgr.at<cv::Vec3b>(static_cast<int>(std::lround(c.y())), static_cast<int>(std::lround(c.x())));
    // Orange, shaded (ambient 0.55 facing the camera): red high, blue low, green about 0.43 of red.
    EXPECT_GT(centre[2], 120);
    EXPECT_LT(centre[0], 40);
    EXPECT_GT(centre[2], 1.8 * centre[1]);
  }
  EXPECT_GE(checked, 2);
}

// A ball beside the camera whose silhouette cone just grazes the image plane projects to an outline up to
// ~1e9 px (the side robot of kick_series_side saw one): it renders without overflowing the pixel range
// (UBSan), and the pixels it may cover are within the image.
TEST(Renderer, ABallBesideTheCameraIsClippedToTheImage) {
  sc::Scenario s = sc::load_scenario(scenario_path("keeper_lob"));
  s.kicks.clear();
  s.physics.gravity_mps2 = 0.0;
  const sc::SceneSimulator probe(s);
  const msl::geometry::Pose3 pose = probe.camera_pose(0);
  const double d = 0.5, alpha = std::asin(s.ball.radius_m / d);
  double largest = 0.0;
  for (const double margin : {1e-2, 1e-4, 1e-6, 1e-8}) {
    const double off = M_PI / 2 - alpha - margin;  // the outline's far edge `margin` short of 90 deg
    s.ball.initial_position_m = pose.transform(d * Eigen::Vector3d(std::sin(off), 0.0, std::cos(off)));
    const sc::SceneSimulator sim(s);
    const sc::Renderer renderer(sim);
    const auto f = renderer.render_frame(0);
    ASSERT_EQ(f.bgr.cols, 640);
    ASSERT_EQ(f.spheres.size(), 1u);
    EXPECT_FALSE(f.spheres[0].inside_image);
    if (f.spheres[0].in_front) largest = std::max(largest, f.spheres[0].projection.outline_radius_px);
  }
  EXPECT_GT(largest, 1e5);
}

TEST(DatasetExport, WritesTheDatasetLayout) {
  const sc::SceneSimulator sim(sc::load_scenario(scenario_path("moving_lob")));
  const auto dir = std::filesystem::temp_directory_path() / "msl_scene_export_test";
  std::filesystem::remove_all(dir);
  const auto s = sc::export_dataset(sim, dir.string(), 0.2, 1'000'000'000);
  EXPECT_EQ(s.frames, 6u);
  EXPECT_EQ(s.imu_samples, 40u);
  for (const char* f :
       {"cam0/data.csv", "cam0/sensor.yaml", "imu0/data.csv", "imu0/sensor.yaml", "joints0/data.csv",
        "joints0/sensor.yaml", "robot.yaml", "ball0/data.csv", "robot0/data.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  std::ifstream csv(dir / "cam0/data.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(header, "#timestamp [ns],filename");
  EXPECT_EQ(first, "1000000000,1000000000.png");
  const cv::Mat img = cv::imread((dir / "cam0/data/1000000000.png").string());
  EXPECT_EQ(img.cols, 640);
  EXPECT_EQ(img.rows, 480);
  std::filesystem::remove_all(dir);
}

TEST(Scene, TeamExportWritesEachRobotOnItsClockAndTheBallOnceAndRefusesDifferentBalls) {
  const sc::SceneSimulator keeper(sc::load_scenario(scenario_path("keeper_lob")));
  const sc::SceneSimulator side(sc::load_scenario(scenario_path("keeper_lob_side")));
  const auto dir = std::filesystem::temp_directory_path() / "msl_scene_team_export_test";
  std::filesystem::remove_all(dir);
  const auto s = sc::export_team_dataset({{"robot1", &keeper, 0}, {"robot2", &side, 2'000'000}}, dir.string(),
                                         0.1, 1'000'000'000);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].frames, 3u);
  for (const char* f :
       {"team.yaml", "ball0/data.csv", "robot1/cam0/data.csv", "robot2/robot.yaml", "robot2/robot0/data.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  EXPECT_FALSE(std::filesystem::exists(dir / "robot1/ball0"));
  std::ifstream csv(dir / "robot2/cam0/data.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(first, "1002000000,1002000000.png");  // the robot's clock: team time + its offset
  std::ifstream team(dir / "team.yaml");
  const std::string yaml((std::istreambuf_iterator<char>(team)), std::istreambuf_iterator<char>());
  EXPECT_NE(yaml.find("robots: [robot1, robot2]"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("robot2: 2000000"), std::string::npos) << yaml;
  std::filesystem::remove_all(dir);

  // Another kick is not the same ball: one truth at the top would be wrong for one of them.
  const sc::SceneSimulator other(sc::load_scenario(scenario_path("high_lob_far")));
  try {
    sc::export_team_dataset({{"robot1", &keeper, 0}, {"robot2", &other, 0}}, dir.string(), 0.5);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("same balls"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(Scene, TwoBallsInFlightRenderedAndExported) {
  // GIVEN the shipped two-ball scenario.
  const sc::SceneSimulator sim(sc::load_scenario(scenario_path("two_balls")));
  ASSERT_EQ(sim.ball_count(), 2);
  ASSERT_EQ(sim.ball_kicks(1).size(), 1u);
  // WHEN both are in flight (0.8 s) THEN they are apart, and the renderer draws both as balls in the image.
  const msl::TimeNs t = 800'000'000;
  EXPECT_EQ(sim.ball(t, 0).phase, sc::BallState::Phase::kFlight);
  EXPECT_EQ(sim.ball(t, 1).phase, sc::BallState::Phase::kFlight);
  EXPECT_GT((sim.ball(t, 0).position_m - sim.ball(t, 1).position_m).norm(), 1.0);
  const auto frame = sc::Renderer(sim).render_frame(24);
  int balls_in_view = 0;
  for (const auto& s : frame.spheres) balls_in_view += s.is_ball && s.inside_image;
  EXPECT_EQ(balls_in_view, 2);
  // AND the dataset export writes each ball's truth (ball0, ball1) on the IMU clock.
  const auto dir = std::filesystem::temp_directory_path() / "msl_scene_two_balls_test";
  std::filesystem::remove_all(dir);
  sc::export_dataset(sim, dir.string(), 0.1, 1'000'000'000);
  for (const char* f : {"ball0/data.csv", "ball1/data.csv"}) {
    std::ifstream csv(dir / f);
    std::string line;
    int rows = -1;
    while (std::getline(csv, line)) ++rows;
    EXPECT_EQ(rows, 20) << f;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "ball2"));
  std::filesystem::remove_all(dir);
}

TEST(Scenario, OtherBallsTakeTheFirstBallsRadius) {
  const auto s = sc::load_scenario_string(
      "ball: {radius_m: 0.12}\nother_balls:\n  - {initial_position_m: [1, 2, 0.12], kicks: [{time_s: 0.5, "
      "position_m: [1, 2, 0.12], velocity_mps: [0, 0, 3]}, {time_s: 0.2, position_m: [1, 2, 0.12], "
      "velocity_mps: [0, 0, 2]}]}\n",
      "t.yaml");
  ASSERT_EQ(s.other_balls.size(), 1u);
  EXPECT_DOUBLE_EQ(s.other_balls[0].ball.radius_m, 0.12);
  ASSERT_EQ(s.other_balls[0].kicks.size(), 2u);
  EXPECT_DOUBLE_EQ(s.other_balls[0].kicks[0].time_s, 0.2);  // sorted
  try {
    sc::load_scenario_string("other_balls:\n  - {radius_m: 0.2}\n", "t.yaml");
    FAIL() << "a second radius accepted";
  } catch (const sc::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:2: key 'other_balls[0].radius_m'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(sc::load_scenario_string("other_balls:\n  - {colour: [1, 2, 3]}\n", "t"), sc::ScenarioError);
}
