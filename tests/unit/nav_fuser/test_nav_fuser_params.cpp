// The shipped config/nav_fuser.yaml loads with the node's declarations and equals the in-code defaults; the
// scenario's robot description starts the fuser where the scene's robot starts.
#include <gtest/gtest.h>

#include "msl/geometry/pose.hpp"
#include "msl/nav_fuser/nav_fuser.hpp"
#include "msl/robot_sim/scene_truth.hpp"
#include "msl/robot_sim/sensors.hpp"
#include "msl/scene/robot_of_scenario.hpp"
#include "msl/scene/scene.hpp"
#include "nav_fuser_params.hpp"

namespace msl::nav_fuser {
namespace {

TEST(NavFuserConfig, ShippedFileLoadsAndMatchesDefaults) {
  NavFuserNodeParams p;
  params::ParameterSet set("nav_fuser");
  declare_parameters(set, &p);
  set.load_file(std::string(MSL_SOURCE_DIR) + "/config/nav_fuser.yaml");
  finalize(&p);
  const NavFuserParams d;
  EXPECT_EQ(p.core.wheels.encoder_ticks_per_rev, d.wheels.encoder_ticks_per_rev);
  EXPECT_DOUBLE_EQ(p.core.gating.wheel_chi2, d.gating.wheel_chi2);
  EXPECT_DOUBLE_EQ(p.core.process.accel_sigma_mps2, d.process.accel_sigma_mps2);
  EXPECT_DOUBLE_EQ(p.core.input.fusion_delay_s, d.input.fusion_delay_s);
  for (int i = 0; i < 16; ++i)
    EXPECT_NEAR(p.core.camera.T_kicker_camera[i], d.camera.T_kicker_camera[i], 1e-12);
  EXPECT_EQ(p.frames.camera, "camera");
}

TEST(NavFuserConfig, UnknownKeyIsRejected) {
  NavFuserNodeParams p;
  params::ParameterSet set("nav_fuser");
  declare_parameters(set, &p);
  EXPECT_THROW(set.load_string("wheels: {radius: 0.05}\n", "test.yaml"), params::ParameterError);
}

// GIVEN the scenario the camera renders, robot_sim's sensors from it (4096-tick encoders, 5 mrad/s gyro bias)
// THEN the fuser started from the scenario tracks the scene's robot and camera over the scenario.
TEST(NavFuserScene, TracksTheSharedScenario) {
  const auto scene = std::make_shared<const scene::SceneSimulator>(
      scene::load_scenario(std::string(MSL_SOURCE_DIR) + "/config/scenarios/moving_lob.yaml"));
  robot_sim::SensorParams sp = robot_sim::sensor_params_from(scene->scenario(), 4096);
  sp.gyro_bias_radps = Eigen::Vector3d(0, 0, 0.005);
  robot_sim::SensorSimulator sim(robot_sim::scene_truth(scene), sp);
  NavFuserNodeParams node_params;
  apply_robot(scene::robot_description(scene->scenario()), &node_params);
  const NavFuserParams params = node_params.core;
  NavFuser fuser(params);
  robot_sim::SensorBatch batch;
  sim.advance_to(from_seconds(scene->scenario().duration_s), &batch);
  std::size_t ij = 0;
  std::vector<NavOutput> out;
  for (const auto& m : batch.imu) {
    while (ij < batch.joints.size() && batch.joints[ij].t <= m.t) {
      const auto& j = batch.joints[ij++];
      fuser.add_joints(JointSample{j.t, j.left_wheel_rad, j.right_wheel_rad, j.kicker_rad});
    }
    fuser.add_imu(ImuSample{m.t, m.gyro_radps, m.accel_mps2});
    fuser.process(&out);
  }
  fuser.flush(&out);
  ASSERT_FALSE(out.empty());
  double max_cam = 0.0, max_deg = 0.0;
  for (const NavOutput& o : out) {
    const geometry::Pose3 truth = scene->camera_pose(o.stamp);
    max_cam = std::max(max_cam, (o.T_world_camera.translation - truth.translation).norm());
    max_deg = std::max(max_deg, o.T_world_camera.rotation.angularDistance(truth.rotation) * 180 / M_PI);
  }
  std::printf("scenario %s: %zu outputs, camera position error max %.4f m, rotation max %.3f deg\n",
              scene->scenario().name.c_str(), out.size(), max_cam, max_deg);
  EXPECT_LT(max_cam, 0.03);
  EXPECT_LT(max_deg, 0.5);
}

}  // namespace
}  // namespace msl::nav_fuser
