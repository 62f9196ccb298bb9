// Real-DDS test (domain 87): msl_robot_sim (scenario moving_lob, 3 s, time zero 2-3 s in the future) ->
// msl_nav_fuser (initial pose from the same scenario) -> this process counting /odom and /tf.
#include <gtest/gtest.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <signal.h>
#include <sys/wait.h>
#include <tf2_msgs/msg/TFMessagePubSubTypes.h>
#include <unistd.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "msl/common/node.hpp"
#include "msl/common/ros_time.hpp"
#include "msl/common/signals.hpp"
#include "msl/scene/scene.hpp"

namespace {

pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    msl::runtime::unblock_termination_signals();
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

TEST(NavFuserDds, RobotSimToNavFuserToOdomSubscriber) {
  const std::string bin = MSL_BIN_DIR;
  const std::string src = MSL_SOURCE_DIR;
  const std::string scenario = src + "/config/scenarios/moving_lob.yaml";
  const std::string domain = "node.domain_id=87";

  msl::runtime::NodeOptions options;
  options.name = "odom_counter";
  options.domain_id = 87;
  msl::runtime::Node node(options);
  std::vector<msl::TimeNs> stamps;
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
  ASSERT_GT(describe, 0);
  int describe_status = 0;
  ASSERT_EQ(::waitpid(describe, &describe_status, 0), describe);
  ASSERT_TRUE(WIFEXITED(describe_status) && WEXITSTATUS(describe_status) == 0);
  const pid_t fuser = spawn({bin + "/msl_nav_fuser", "--config", src + "/config/nav_fuser.yaml", "--set",
                             "robot=" + robot, "--set", domain});
  // A whole second: msl_params reads int64 through a double (exact only to 256 ns at today's epoch).
  const msl::TimeNs time_zero = (msl::runtime::Node::now() / 1'000'000'000 + 3) * 1'000'000'000;
  const pid_t sim = spawn({bin + "/msl_robot_sim", "--config", src + "/config/robot_sim.yaml", "--set",
                           "scenario_path=" + scenario, "--set", "duration_s=3", "--set",
                           "time_zero_ns=" + std::to_string(time_zero), "--set", domain});
  ASSERT_GT(fuser, 0);
  ASSERT_GT(sim, 0);
  // GIVEN discovery during the 2 s before time zero; WHEN robot_sim plays 3 s; THEN it exits 0.
  std::thread reaper;
  int sim_code = -1;
  reaper = std::thread([&] { sim_code = wait_exit(sim); });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while (std::chrono::steady_clock::now() < deadline && sim_code == -1)
    node.spin_once(std::chrono::milliseconds(10));
  reaper.join();
  for (int i = 0; i < 50; ++i) node.spin_once(std::chrono::milliseconds(10));
  kill(fuser, SIGINT);
  EXPECT_EQ(wait_exit(fuser), 0);
  EXPECT_EQ(sim_code, 0);

  // 3 s of IMU at 200 Hz = 600 samples; best effort in, reliable out: allow 10 % loss at start-up.
  std::printf("odom received %zu, tf messages %zu (%zu transforms)\n", stamps.size(), tf_messages,
              tf_transforms);
  EXPECT_GE(stamps.size(), 540u);
  EXPECT_LE(stamps.size(), 601u);
  EXPECT_EQ(tf_transforms, 3 * tf_messages);
  EXPECT_GE(tf_messages, 540u);
  for (std::size_t i = 1; i < stamps.size(); ++i) ASSERT_GT(stamps[i], stamps[i - 1]);
  ASSERT_FALSE(stamps.empty());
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
}

}  // namespace
