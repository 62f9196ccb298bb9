// The one DATASET.md reader/writer: lines read back as written (exact ns stamps, doubles round-trip), errors
// with file:line, optional streams, the foreign datasets as they are, a team's team.yaml, and the track CSV.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include "msl/dataset/dataset.hpp"
#include "msl/dataset/team.hpp"
#include "msl/dataset/track_csv.hpp"

namespace ds = msl::dataset;
namespace fs = std::filesystem;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  for (const char* sub : {"cam0", "joints0", "imu0", "ball0", "robot0"}) fs::create_directories(d / sub);
  return d;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ds::DatasetError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Dataset, WrittenLinesReadBackExactly) {
  const fs::path d = fresh("msl_dataset_roundtrip");
  const ds::JointRow j{1700000000000000001LL, 0.1, -2.0 / 3.0, 1e-9};
  const ds::ImuRow i{1700000000005000001LL, {0.0, -1.0 / 7.0, 0.5}, {0.1, 0.0, 9.81}};
  const ds::BallRow b{1700000000000000003LL, {-3.5, 0.6, 0.11}, {-7.2, 0.3, 5.66}};
  const ds::RobotRow r{1700000000000000004LL, -10.2, 0.0, -0.17453292519943295};
  std::ofstream(d / ds::kImages) << ds::kImagesHeader << "\n"
                                 << ds::image_line({1700000000000000000LL, "a.png"}) << "\r\n";
  std::ofstream(d / ds::kJoints) << ds::joints_header() << "\n" << ds::joint_line(j) << "\n";
  std::ofstream(d / ds::kImu) << ds::kImuHeader << "\n" << ds::imu_line(i) << "\n";
  std::ofstream(d / ds::kBallTruth) << ds::kBallTruthHeader << "\n" << ds::ball_line(b) << "\n";
  std::ofstream(d / ds::kRobotTruth) << ds::kRobotTruthHeader << "\n" << ds::robot_line(r) << "\n";
  const auto images = ds::read_images(d.string());
  ASSERT_EQ(images.size(), 1u);
  EXPECT_EQ(images[0].stamp, 1700000000000000000LL);
  EXPECT_EQ(images[0].file, "a.png");
  EXPECT_EQ(ds::image_folder(d.string()), (d / "cam0/data").string());
  const auto joints = ds::read_joints(d.string());
  ASSERT_EQ(joints.size(), 1u);
  EXPECT_EQ(joints[0].stamp, j.stamp);  // beyond 2^53: exact
  EXPECT_EQ(joints[0].right_wheel_rad, j.right_wheel_rad);
  EXPECT_EQ(joints[0].kicker_rad, j.kicker_rad);
  const auto imu = ds::read_imu(d.string());
  ASSERT_EQ(imu.size(), 1u);
  EXPECT_EQ(imu[0].gyro_radps.y(), i.gyro_radps.y());
  EXPECT_EQ(ds::imu_line(imu[0]), ds::imu_line(i));
  EXPECT_EQ(ds::read_ball_truth(d.string())[0].velocity_mps.z(), 5.66);
  // A second ball in flight at once is ball1; a gap (no ball2) ends the count.
  EXPECT_EQ(ds::ball_truth_count(d.string()), 1);
  fs::create_directories(d / "ball1");
  fs::create_directories(d / "ball3");
  std::ofstream(d / ds::ball_truth_file(1)) << ds::kBallTruthHeader << "\n" << ds::ball_line(b) << "\n";
  std::ofstream(d / ds::ball_truth_file(3)) << ds::kBallTruthHeader << "\n" << ds::ball_line(b) << "\n";
  EXPECT_EQ(ds::ball_truth_count(d.string()), 2);
  EXPECT_EQ(ds::read_ball_truth(d.string(), 1).size(), 1u);
  EXPECT_EQ(ds::ball_truth_file(0), ds::kBallTruth);
  EXPECT_EQ(ds::read_robot_truth(d.string())[0].theta_rad, r.theta_rad);
  EXPECT_EQ(ds::epoch(d.string()), 1700000000000000000LL);
  EXPECT_EQ(ds::imu_line(i).find("9.81"), ds::imu_line(i).size() - 4);  // short where short reads back
}

TEST(Dataset, ErrorsNameFileAndLineAndMissingStreamsAreEmpty) {
  const fs::path d = fresh("msl_dataset_errors");
  EXPECT_NE(error_of([&] { ds::read_images(d.string()); }).find("cam0/data.csv: cannot open"),
            std::string::npos);
  std::ofstream(d / ds::kImages) << ds::kImagesHeader << "\n";
  EXPECT_NE(error_of([&] { ds::read_images(d.string()); }).find("lists no images"), std::string::npos);
  std::ofstream(d / ds::kImages) << ds::kImagesHeader << "\n17x,a.png\n";
  EXPECT_NE(error_of([&] { ds::read_images(d.string()); }).find("data.csv:2: bad timestamp '17x'"),
            std::string::npos);
  std::ofstream(d / ds::kImu) << ds::kImuHeader << "\n1,0,0,0,0,0,9.8\n2,0,0,nan?,0,0,9.8\n";
  EXPECT_NE(error_of([&] { ds::read_imu(d.string()); }).find("imu0/data.csv:3: not a number: 'nan?'"),
            std::string::npos);
  std::ofstream(d / ds::kJoints) << ds::joints_header() << "\n5,0,0,0\n5,0,0,0\n";
  EXPECT_NE(error_of([&] { ds::read_joints(d.string()); }).find("not strictly increasing at row 2"),
            std::string::npos);
  fs::remove(d / ds::kJoints);
  EXPECT_TRUE(ds::read_joints(d.string()).empty());
  EXPECT_TRUE(ds::read_ball_truth(d.string()).empty());
}

TEST(Dataset, ReadsTheForeignDatasetsAsTheyAre) {
  for (const char* name : {"keeper_lob_s101", "high_lob_s101"}) {
    const std::string root = std::string(MSL_SOURCE_DIR) + "/../shared/datasets/" + name;
    if (!fs::exists(root)) continue;
    const auto images = ds::read_images(root);
    const auto joints = ds::read_joints(root);
    const auto imu = ds::read_imu(root);
    const auto ball = ds::read_ball_truth(root);
    std::printf("%s: %zu images, %zu joint, %zu imu, %zu ball truth rows\n", name, images.size(),
                joints.size(), imu.size(), ball.size());
    EXPECT_GT(images.size(), 50u);
    EXPECT_GT(joints.size(), 100u);
    EXPECT_GT(imu.size(), 200u);
    EXPECT_GT(ball.size(), 100u);
    EXPECT_TRUE(fs::exists(ds::image_folder(root) + "/" + images[0].file));
    EXPECT_EQ(*ds::epoch(root), images[0].stamp);
  }
}

TEST(TrackCsv, HeaderAndRowHaveTheSameColumnsAndPhaseNamesFollowTheMessageCodes) {
  ds::TrackCsvRow r;
  r.stamp = 5033333333;
  r.id = 7;
  r.phase = 2;
  r.measurements = 9;
  r.p[2] = 1.75;
  r.impact = ds::TrackCsvImpact{5800000000, 6.5, -1.0, 0.2, 0.3};
  r.motion = 1;
  r.drag_coefficient = 0.27;
  const std::string line = ds::track_csv_line(r);
  EXPECT_EQ(line,
            "5033333333,7,ekf,9,0.000000,0.000000,1.750000,0.000000,0.000000,0.000000,5800000000,6.500000,-1."
            "000000,"
            "0.200000,0.300000,0.0000,0.0000,0,rolling,0.2700,0.0000");
  const auto columns = [](const std::string& s) { return std::count(s.begin(), s.end(), ',') + 1; };
  EXPECT_EQ(columns(line), columns(ds::kTrackCsvHeader));
  r.impact.reset();
  EXPECT_EQ(columns(ds::track_csv_line(r)), columns(ds::kTrackCsvHeader));
  EXPECT_STREQ(ds::track_phase_name(0), "tentative");
  EXPECT_STREQ(ds::track_phase_name(1), "ml");
  EXPECT_STREQ(ds::track_phase_name(3), "lost");
}

TEST(TeamDataset, TeamYamlReadsBackAndAFolderWithoutItIsATeamOfOne) {
  const fs::path d = fs::temp_directory_path() / "msl_team_layout";
  fs::remove_all(d);
  fs::create_directories(d / "robot1");
  fs::create_directories(d / "robot2");
  ds::write_team_yaml(d.string(), {{"robot1", "", 0}, {"robot2", "", -3000000}}, "a test");
  const ds::TeamLayout team = ds::read_team(d.string());
  EXPECT_TRUE(team.team);
  ASSERT_EQ(team.robots.size(), 2u);
  EXPECT_EQ(team.robots[0].name, "robot1");
  EXPECT_EQ(team.robots[0].clock_offset_ns, 0);
  EXPECT_EQ(team.robots[1].clock_offset_ns, -3000000);
  EXPECT_EQ(fs::path(team.robots[1].root), d / "robot2");
  EXPECT_EQ(team.truth_root, d.string());

  const ds::TeamLayout one = ds::read_team((d / "robot1").string());
  EXPECT_FALSE(one.team);
  ASSERT_EQ(one.robots.size(), 1u);
  EXPECT_EQ(one.robots[0].name, "robot1");
  EXPECT_EQ(one.truth_root, (d / "robot1").string());
  fs::remove_all(d);
}

TEST(TeamDataset, BadTeamYamlIsNamedWithTheKey) {
  const fs::path d = fs::temp_directory_path() / "msl_team_bad";
  fs::remove_all(d);
  fs::create_directories(d / "robot1");
  const auto error = [&](const std::string& yaml) {
    std::ofstream(d / "team.yaml") << yaml;
    return error_of([&] { ds::read_team(d.string()); });
  };
  const auto has = [](const std::string& e, const std::string& part) {
    return e.find(part) != std::string::npos && e.find("team.yaml") != std::string::npos;
  };
  EXPECT_TRUE(has(error("robots: [robot1]\nrobot: x\n"), "unknown key 'robot'"));
  EXPECT_TRUE(has(error("robots: []\n"), "key 'robots'"));
  EXPECT_TRUE(has(error("clock_offset_ns: {}\n"), "key 'robots'"));
  EXPECT_TRUE(has(error("robots: [robot1, robot2]\n"), "no folder"));
  EXPECT_TRUE(has(error("robots: [robot1, robot1]\n"), "listed twice"));
  EXPECT_TRUE(has(error("robots: [../robot1]\n"), "not a folder name"));
  EXPECT_TRUE(has(error("robots: [robot1]\nclock_offset_ns: {robot9: 5}\n"), "not in robots"));
  EXPECT_TRUE(has(error("robots: [robot1]\nclock_offset_ns: {robot1: 2.5e6}\n"), "expected an integer"));
  EXPECT_TRUE(has(error("robots: [robot1\n"), "team.yaml:"));
  EXPECT_EQ(error("robots: [robot1]\nclock_offset_ns: {robot1: 2500000}\n"), "");
  fs::remove_all(d);
}
