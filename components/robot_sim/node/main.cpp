// msl_robot_sim: the robot's sensors on the scenario timeline. /robot/joint_states (wheel angles with encoder
// quantisation, kicker angle) at joint_rate_hz, /robot/imu (gyro + accelerometer, bias + white noise) at the
// IMU rate, ground truth on /sim/ball_truth (msl_msgs/BallState) and /sim/robot_truth (nav_msgs/Odometry).
// Source: the scenario YAML the synthetic camera renders, a dataset folder (joints0 + imu0), or a built-in
// drive. Stamps: time_zero_ns + scenario time (time_zero_ns = 0: now at start), paced by the wall clock.
#include <msl_msgs/msg/BallStatePubSubTypes.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <sensor_msgs/msg/ImuPubSubTypes.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>

#include <cmath>
#include <memory>

#include "msl/common/fault_windows.hpp"
#include "msl/common/node.hpp"
#include "msl/common/ros_time.hpp"
#include "msl/common/signals.hpp"
#include "msl/robot_sim/dataset.hpp"
#include "msl/robot_sim/scene_truth.hpp"
#include "msl/robot_sim/sensors.hpp"
#include "robot_sim_params.hpp"

namespace {
using msl::TimeNs;
using msl::robot_sim::RobotSimNodeParams;

sensor_msgs::msg::JointState joint_message(const msl::robot_sim::JointReading& j, TimeNs stamp,
                                           const RobotSimNodeParams& p) {
  sensor_msgs::msg::JointState m;
  m.header().stamp(msl::runtime::to_ros_time(stamp));
  m.header().frame_id(p.base_frame);
  m.name({p.left_wheel_joint, p.right_wheel_joint, p.kicker_joint});
  m.position({j.left_wheel_rad, j.right_wheel_rad, j.kicker_rad});
  return m;
}

sensor_msgs::msg::Imu imu_message(const msl::robot_sim::ImuReading& r, TimeNs stamp,
                                  const RobotSimNodeParams& p, double gyro_var, double accel_var) {
  sensor_msgs::msg::Imu m;
  m.header().stamp(msl::runtime::to_ros_time(stamp));
  m.header().frame_id(p.base_frame);
  std::array<double, 9> none{};
  none[0] = -1.0;  // no orientation estimate
  m.orientation_covariance(none);
  m.angular_velocity().x(r.gyro_radps.x());
  m.angular_velocity().y(r.gyro_radps.y());
  m.angular_velocity().z(r.gyro_radps.z());
  m.linear_acceleration().x(r.accel_mps2.x());
  m.linear_acceleration().y(r.accel_mps2.y());
  m.linear_acceleration().z(r.accel_mps2.z());
  std::array<double, 9> g{}, a{};
  for (int i = 0; i < 3; ++i) {
    g[i * 4] = gyro_var;
    a[i * 4] = accel_var;
  }
  m.angular_velocity_covariance(g);
  m.linear_acceleration_covariance(a);
  return m;
}

nav_msgs::msg::Odometry robot_truth_message(const msl::robot_sim::RobotTruth& r, TimeNs stamp,
                                            const RobotSimNodeParams& p) {
  nav_msgs::msg::Odometry m;
  m.header().stamp(msl::runtime::to_ros_time(stamp));
  m.header().frame_id(p.world_frame);
  m.child_frame_id(p.base_frame);
  m.pose().pose().position().x(r.pose.x_m);
  m.pose().pose().position().y(r.pose.y_m);
  m.pose().pose().orientation().z(std::sin(0.5 * r.pose.theta_rad));
  m.pose().pose().orientation().w(std::cos(0.5 * r.pose.theta_rad));
  m.twist().twist().linear().x(r.v_mps);
  m.twist().twist().angular().z(r.omega_radps);
  return m;
}
}  // namespace

int main(int argc, char** argv) {
  msl::runtime::SignalWatcher signals;
  RobotSimNodeParams p;
  msl::params::ParameterSet params("robot_sim");
  msl::robot_sim::declare_parameters(params, &p);
  msl::runtime::NodeOptions options;
  // Sources (before DDS, also by --check-params: a bad file ends the process with its reason).
  std::shared_ptr<const msl::scene::SceneSimulator> scene;
  std::unique_ptr<msl::robot_sim::SensorSimulator> sensors;
  msl::robot_sim::RobotDataset dataset;
  msl::robot_sim::SensorParams sp;
  std::vector<msl::FaultWindow> faults;
  const auto load_source = [&] {
    faults = msl::parse_fault_windows(p.faults, msl::robot_sim::robot_sim_fault_kinds());
    if (p.source == "scenario") {
      scene = std::make_shared<const msl::scene::SceneSimulator>(msl::scene::load_scenario(p.scenario_path));
      sp = msl::robot_sim::sensor_params_from(scene->scenario(), p.encoder_ticks_per_rev);
    } else if (p.source == "dataset") {
      if (p.dataset_path.empty())
        throw std::runtime_error("key 'dataset_path': required for source = dataset");
      dataset = msl::robot_sim::load_robot_dataset(p.dataset_path);
    }
  };
  if (auto code = msl::runtime::load_parameters(argc, argv, params, &options, load_source)) return *code;
  sp.joint_rate_hz = p.joint_rate_hz;
  if (p.imu_rate_hz > 0) sp.imu_rate_hz = p.imu_rate_hz;
  sp.encoder_ticks_per_rev = p.encoder_ticks_per_rev;
  sp.wheel_angle_noise_rad = p.wheel_angle_noise_rad;
  sp.gyro_bias_radps = Eigen::Vector3d(p.gyro_bias_radps[0], p.gyro_bias_radps[1], p.gyro_bias_radps[2]);
  sp.accel_bias_mps2 = Eigen::Vector3d(p.accel_bias_mps2[0], p.accel_bias_mps2[1], p.accel_bias_mps2[2]);
  if (p.seed > 0) sp.seed = static_cast<std::uint32_t>(p.seed);
  msl::robot_sim::TruthFunction truth;
  if (scene) {
    truth = msl::robot_sim::scene_truth(scene);
  } else if (p.source == "drive") {
    truth = msl::robot_sim::drive_truth(msl::robot_sim::example_drive_profile());
  }
  if (truth) sensors = std::make_unique<msl::robot_sim::SensorSimulator>(truth, sp);
  msl::robot_sim::TruthFunction truth_for_topics = truth;  // a second cursor (drive truth is stateful)
  if (p.source == "drive")
    truth_for_topics = msl::robot_sim::drive_truth(msl::robot_sim::example_drive_profile());

  msl::runtime::Node node(options);
  const auto on_signal = signals.on_signal([&node](int) { node.request_shutdown(); });
  auto joints_pub = node.create_publisher<sensor_msgs::msg::JointStatePubSubType>(msl::topics::kJointStates);
  auto imu_pub = node.create_publisher<sensor_msgs::msg::ImuPubSubType>(msl::topics::kImu);
  auto ball_pub = node.create_publisher<msl_msgs::msg::BallStatePubSubType>(msl::topics::kBallTruth);
  auto robot_pub = node.create_publisher<nav_msgs::msg::OdometryPubSubType>(msl::topics::kRobotTruth);

  const TimeNs time_zero = (p.time_zero_ns > 0 ? p.time_zero_ns : msl::runtime::Node::now()) +
                           msl::from_seconds(p.time_zero_delay_s);
  const double gyro_var = sp.gyro_noise_density * sp.gyro_noise_density * sp.imu_rate_hz;
  const double accel_var = sp.accel_noise_density * sp.accel_noise_density * sp.imu_rate_hz;
  const TimeNs duration = msl::from_seconds(p.duration_s);
  node.log().info("running: source " + p.source + ", time zero " + std::to_string(time_zero) +
                  " ns, publishing " + node.topic_name(msl::topics::kJointStates.name) + " + " +
                  node.topic_name(msl::topics::kImu.name));
  node.diagnostics().set_status(msl::runtime::Level::kOk, "publishing");
  if (!faults.empty()) node.log().warn("injecting sensor faults: " + msl::fault_list(p.faults));
  std::uint64_t imu_withheld = 0, joints_shifted = 0;
  // t: the sample's scenario time (where fault windows are).
  const auto publish_imu = [&](const msl::robot_sim::ImuReading& r, TimeNs t, TimeNs stamp) {
    if (msl::active_fault(faults, "imu_stall", t)) {
      node.diagnostics().set("imu_withheld_by_fault", std::to_string(++imu_withheld));
      return;
    }
    imu_pub->publish(imu_message(r, stamp, p, gyro_var, accel_var));
  };
  const auto publish_joints = [&](const msl::robot_sim::JointReading& j, TimeNs t, TimeNs stamp) {
    if (const auto* jump = msl::active_fault(faults, "joint_time_jump", t)) {
      stamp += msl::from_seconds(jump->value);
      node.diagnostics().set("joints_shifted_by_fault", std::to_string(++joints_shifted));
    }
    joints_pub->publish(joint_message(j, stamp, p));
  };
  std::size_t next_joint = 0, next_imu = 0;
  std::int64_t next_truth = 0;
  while (node.ok()) {
    const TimeNs t = msl::runtime::Node::now() - time_zero;  // scenario time now
    if (duration > 0 && t > duration) break;
    if (t >= 0 && sensors) {
      msl::robot_sim::SensorBatch batch;
      sensors->advance_to(t, &batch);
      // Interleave in time order (joints first at equal stamps), as a robot's drivers would.
      std::size_t ij = 0, ii = 0;
      while (ij < batch.joints.size() || ii < batch.imu.size()) {
        if (ii >= batch.imu.size() || (ij < batch.joints.size() && batch.joints[ij].t <= batch.imu[ii].t)) {
          publish_joints(batch.joints[ij], batch.joints[ij].t, time_zero + batch.joints[ij].t);
          ++ij;
        } else {
          publish_imu(batch.imu[ii], batch.imu[ii].t, time_zero + batch.imu[ii].t);
          ++ii;
        }
      }
      if (p.ball_truth_rate_hz > 0) {
        for (;;) {
          const TimeNs tt = std::llround(static_cast<double>(next_truth) * 1e9 / p.ball_truth_rate_hz);
          if (tt > t) break;
          ++next_truth;
          robot_pub->publish(robot_truth_message(truth_for_topics(tt), time_zero + tt, p));
          if (!scene) continue;
          for (int i = 0; i < scene->ball_count(); ++i) {
            const msl::scene::BallState b = scene->ball(tt, i);
            msl_msgs::msg::BallState m;
            m.header().stamp(msl::runtime::to_ros_time(time_zero + tt));
            m.header().frame_id(p.world_frame);
            m.position().x(b.position_m.x());
            m.position().y(b.position_m.y());
            m.position().z(b.position_m.z());
            m.velocity().x(b.velocity_mps.x());
            m.velocity().y(b.velocity_mps.y());
            m.velocity().z(b.velocity_mps.z());
            m.in_flight(b.phase == msl::scene::BallState::Phase::kFlight);
            m.ball_id(static_cast<std::uint8_t>(i));
            ball_pub->publish(m);
          }
        }
      }
    } else if (t >= 0 && p.source == "dataset") {
      const auto stamp_of = [&](TimeNs td) {
        return p.dataset_rebase ? time_zero + (td - dataset.epoch) : td;
      };
      while (next_joint < dataset.joints.size() || next_imu < dataset.imu.size()) {
        const bool joint_first =
            next_imu >= dataset.imu.size() ||
            (next_joint < dataset.joints.size() && dataset.joints[next_joint].t <= dataset.imu[next_imu].t);
        const TimeNs td = joint_first ? dataset.joints[next_joint].t : dataset.imu[next_imu].t;
        if (td - dataset.epoch > t) break;
        if (joint_first) {
          publish_joints(dataset.joints[next_joint++], td - dataset.epoch, stamp_of(td));
        } else {
          publish_imu(dataset.imu[next_imu++], td - dataset.epoch, stamp_of(td));
        }
      }
      if (next_joint >= dataset.joints.size() && next_imu >= dataset.imu.size()) {
        node.log().info("dataset finished");
        break;
      }
    }
    node.diagnostics().set("joints_published", std::to_string(joints_pub->published()));
    node.diagnostics().set("imu_published", std::to_string(imu_pub->published()));
    node.spin_once(std::chrono::milliseconds(1));
  }
  for (int i = 0; i < 10; ++i) node.spin_once(std::chrono::milliseconds(20));  // let the last samples leave
  std::printf("robot_sim: published %llu joint states, %llu imu samples\n",
              static_cast<unsigned long long>(joints_pub->published()),
              static_cast<unsigned long long>(imu_pub->published()));
  if (!faults.empty())
    std::printf("robot_sim: faults: %llu imu samples withheld, %llu joint stamps shifted\n",
                static_cast<unsigned long long>(imu_withheld),
                static_cast<unsigned long long>(joints_shifted));
  return 0;
}
