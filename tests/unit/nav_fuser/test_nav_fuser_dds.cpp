// Real-DDS test (domains 87, 88): msl_robot_sim (scenario moving_lob, 3 s, time zero 2-3 s in the future) ->
// msl_nav_fuser (initial pose from the same scenario) -> this process counting /odom and /tf.
#include <gtest/gtest.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <signal.h>
#include <sys/wait.h>
#include <tf2_msgs/msg/TFMessagePubSubTypes.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "msl/common/node.hpp"
#include "msl/common/ros_time.hpp"
#include "msl/common/signals.hpp"
#include "msl/scene/scene.hpp"

namespace {

// stdout_path: the child's standard output goes there (the fuser's exit summary).
pid_t spawn(const std::vector<std::string>& args, const std::string& stdout_path = {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    msl::runtime::unblock_termination_signals();
    if (!stdout_path.empty() && !std::freopen(stdout_path.c_str(), "w", stdout)) _exit(126);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// What a run of robot_sim -> nav_fuser -> this process gave.
struct RunResult {
  std::vector<msl::TimeNs> stamps;  ///< of /odom
  std::string fuser_summary;        ///< the fuser's exit summary line
};

// GIVEN discovery during the 2 s before time zero; WHEN robot_sim plays 3 s (the fuser stopped for stall_s
// from 1 s in, when stall_s > 0); THEN both exit 0, /odom and /tf came one per fused IMU sample, the last
// pose matches the scenario's truth.
RunResult run_sim_to_fuser(int domain_id, double stall_s) {
  RunResult result;
  const std::string bin = MSL_BIN_DIR;
  const std::string src = MSL_SOURCE_DIR;
  const std::string scenario = src + "/config/scenarios/moving_lob.yaml";
  const std::string domain = "node.domain_id=" + std::to_string(domain_id);

  msl::runtime::NodeOptions options;
  options.name = "odom_counter";
  options.domain_id = domain_id;
  msl::runtime::Node node(options);
  std::vector<msl::TimeNs>& stamps = result.stamps;
  nav_msgs::msg::Odometry last;
  std::size_t tf_messages = 0, tf_transforms = 0;
  node.create_subscription<nav_msgs::msg::OdometryPubSubType>(
      msl::topics::kOdom, [&](const nav_msgs::msg::Odometry& m, const msl::runtime::SampleMeta&) {
        stamps.push_back(msl::runtime::from_ros_time(m.header().stamp()));
        last = m;
      });
  node.create_subscription<tf2_msgs::msg::TFMessagePubSubType>(
      msl::topics::kTf, [&](const tf2_msgs::msg::TFMessage& m, const msl::runtime::SampleMeta&) {
        ++tf_messages;
        tf_transforms += m.transforms().size();
      });

  // The fuser gets the scenario's robot as a robot description, as sim.yaml gives it.
  const std::string robot = ::testing::TempDir() + "/msl_nav_fuser_dds_robot.yaml";
  const pid_t describe = spawn({bin + "/msl_scene_export", scenario, "--robot-description", robot});
  EXPECT_GT(describe, 0);
  EXPECT_EQ(wait_exit(describe), 0);
  const std::string summary_path = ::testing::TempDir() + "/msl_nav_fuser_dds_summary.txt";
  const pid_t fuser = spawn({bin + "/msl_nav_fuser", "--config", src + "/config/nav_fuser.yaml", "--set",
                             "robot=" + robot, "--set", domain},
                            summary_path);
  // A whole second: msl_params reads int64 through a double (exact only to 256 ns at today's epoch).
  const msl::TimeNs time_zero = (msl::runtime::Node::now() / 1'000'000'000 + 3) * 1'000'000'000;
  const pid_t sim = spawn({bin + "/msl_robot_sim", "--config", src + "/config/robot_sim.yaml", "--set",
                           "scenario_path=" + scenario, "--set", "duration_s=3", "--set",
                           "time_zero_ns=" + std::to_string(time_zero), "--set", domain});
  EXPECT_GT(fuser, 0);
  EXPECT_GT(sim, 0);
  std::thread reaper;
  std::atomic<int> sim_code{-1};
  reaper = std::thread([&] { sim_code = wait_exit(sim); });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  bool stalled = stall_s <= 0.0;
  while (std::chrono::steady_clock::now() < deadline && sim_code == -1) {
    node.spin_once(std::chrono::milliseconds(10));
    if (!stalled && msl::runtime::Node::now() > time_zero + 1'000'000'000) {
      kill(fuser, SIGSTOP);  // descheduled, as on a loaded robot PC; both streams queue in its readers
      std::this_thread::sleep_for(std::chrono::duration<double>(stall_s));
      kill(fuser, SIGCONT);
      stalled = true;
    }
  }
  reaper.join();
  for (int i = 0; i < 50; ++i) node.spin_once(std::chrono::milliseconds(10));
  kill(fuser, SIGINT);
  EXPECT_EQ(wait_exit(fuser), 0);
  EXPECT_EQ(sim_code, 0);
  std::ifstream summary(summary_path);
  for (std::string line; std::getline(summary, line);)
    if (line.rfind("nav_fuser: received", 0) == 0) result.fuser_summary = line;
  std::printf("%s\n", result.fuser_summary.c_str());

  // 3 s of IMU at 200 Hz = 600 samples; best effort in, reliable out: allow 10 % loss at start-up.
  std::printf("odom received %zu, tf messages %zu (%zu transforms)\n", stamps.size(), tf_messages,
              tf_transforms);
  EXPECT_GE(stamps.size(), 540u);
  EXPECT_LE(stamps.size(), 601u);
  EXPECT_EQ(tf_transforms, 3 * tf_messages);
  EXPECT_GE(tf_messages, 540u);
  for (std::size_t i = 1; i < stamps.size(); ++i) EXPECT_GT(stamps[i], stamps[i - 1]);
  if (stamps.empty()) {
    ADD_FAILURE() << "no /odom";
    return result;
  }
  EXPECT_GE(stamps.front(), time_zero);
  EXPECT_LE(stamps.back(), time_zero + 3'000'000'000);
  // THEN the last pose matches the scenario truth at its stamp (same timeline).
  const msl::scene::SceneSimulator scene(msl::scene::load_scenario(scenario));
  const msl::scene::RobotTruth truth = scene.robot(stamps.back() - time_zero);
  const double dx = last.pose().pose().position().x() - truth.pose.x_m;
  const double dy = last.pose().pose().position().y() - truth.pose.y_m;
  std::printf("final position error %.4f m at t = %.3f s\n", std::hypot(dx, dy),
              msl::to_seconds(stamps.back() - time_zero));
  EXPECT_LT(std::hypot(dx, dy), 0.05);
  EXPECT_GT(last.pose().covariance()[0], 0.0);
  return result;
}

TEST(NavFuserDds, RobotSimToNavFuserToOdomSubscriber) {
  const RunResult r = run_sim_to_fuser(87, 0.0);
  EXPECT_NE(r.fuser_summary.find("rejected 0 "), std::string::npos) << r.fuser_summary;
}

// GIVEN the fuser stopped for 0.2 s mid-run (40 IMU and 20 wheel samples queue in its readers, depth 50)
// THEN it fuses every queued IMU sample: it takes both readers' backlogs before fusing. It fused the wheel
// backlog first, which moved the reorder window past the queued IMU samples: 46 of them were rejected as out
// of order in a run where the test machine stalled it.
TEST(NavFuserDds, AStalledFuserLosesNoQueuedImuSample) {
  const RunResult r = run_sim_to_fuser(88, 0.2);
  EXPECT_NE(r.fuser_summary.find("(out of order 0,"), std::string::npos) << r.fuser_summary;
}

}  // namespace
