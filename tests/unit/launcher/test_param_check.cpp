// A node's --check-params errors mapped back to the deployment line that caused them.
#include <gtest/gtest.h>

#include "msl/launcher/param_check.hpp"

namespace msl::launcher {
namespace {

struct Fixture {
  Deployment d;
  Fixture() {
    const auto loaded = parse_deployment(R"(name: robot
processes:
  - name: camera_driver
    executable: msl_camera_driver
    config: cam.yaml
    params:
      source: v4l2
      v4l2: {device: /dev/video2}
  - name: script
    executable: /bin/true
    node_options: false
)",
                                         "/d/robot.yaml", "/d", {});
    EXPECT_TRUE(loaded.errors.empty());
    d = loaded.deployment;
  }
  const ProcessSpec& camera() const { return d.processes[0]; }
};

TEST(ParamCheck, UnknownSetKeyPointsAtItsParamLine) {
  Fixture f;
  ASSERT_EQ(f.camera().param_lines, (std::vector<int>{7, 8}));
  const CheckRun run{2,
                     "configuration error: --set v4l2.device=/dev/video2: camera_driver: key 'v4l2.device': "
                     "unknown key\n"};
  const auto e = diagnose_check(f.d, f.camera(), run);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(
      e[0].text(),
      "/d/robot.yaml:8: key 'processes.camera_driver.params.v4l2.device': unknown key (msl_camera_driver)");
}

TEST(ParamCheck, ConfigFileErrorKeepsItsOwnLineAndPointsAtConfig) {
  Fixture f;
  const CheckRun run{2, "configuration error: /d/cam.yaml:3: camera_driver: key 'fsp': unknown key\n"};
  const auto e = diagnose_check(f.d, f.camera(), run);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].line, 5);
  EXPECT_EQ(e[0].key, "processes.camera_driver.config");
  EXPECT_NE(e[0].message.find("/d/cam.yaml:3: camera_driver: key 'fsp': unknown key"), std::string::npos);
}

TEST(ParamCheck, NodeCheckOnAKeyTheFileDoesNotGiveAndOtherFailures) {
  Fixture f;
  auto e = diagnose_check(
      f.d, f.camera(),
      {2, "configuration error: camera_driver: key 'dataset.path': required by this source\n"});
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].line, 3);  // the process entry
  EXPECT_EQ(e[0].key, "processes.camera_driver.params.dataset.path");
  e = diagnose_check(f.d, f.camera(), {-1, "Segmentation fault\n"});
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].message.find("--check-params failed (exit -1): Segmentation fault"), std::string::npos);
  EXPECT_TRUE(diagnose_check(f.d, f.camera(), {0, "camera_driver: parameters ok\n"}).empty());
}

TEST(ParamCheck, ChecksOnlyNodesAndAppendsTheFlag) {
  Fixture f;
  std::vector<Command> seen;
  const auto e = check_parameters(f.d, [&seen](const std::vector<Command>& c) {
    seen = c;
    return std::vector<CheckRun>{
        {2, "configuration error: --set source=v4l2: camera_driver: key 'source': bad\n"}};
  });
  ASSERT_EQ(seen.size(), 1u);  // the script is not an msl node
  EXPECT_EQ(seen[0].argv.back(), "--check-params");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].line, 7);
}

}  // namespace
}  // namespace msl::launcher
