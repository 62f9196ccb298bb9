// libFuzzer: the dataset reader (DATASET.md) on arbitrary files. The input is the text of up to ten files,
// separated by "\n=====\n" lines, in this order: cam0/data.csv, imu0/data.csv, joints0/data.csv,
// ball0/data.csv, robot0/data.csv, cam0/sensor.yaml, imu0/sensor.yaml, joints0/sensor.yaml, robot.yaml,
// team.yaml (a team of the folders robot1 and robot2, which exist); a section "-" (or a missing one) leaves
// that file out. Every reader either returns or throws its own error
// type naming the file; any other exception is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input.hpp"
#include "msl/dataset/dataset.hpp"
#include "msl/dataset/team.hpp"
#include "msl/robot_description/robot_description.hpp"
#include "msl/robot_sim/dataset.hpp"

namespace {
const char* const kFiles[] = {
    "cam0/data.csv",    "imu0/data.csv",    "joints0/data.csv",    "ball0/data.csv", "robot0/data.csv",
    "cam0/sensor.yaml", "imu0/sensor.yaml", "joints0/sensor.yaml", "robot.yaml",     "team.yaml"};

template <typename F>
void expect_own_errors(F&& read) {
  try {
    read();
  } catch (const msl::dataset::DatasetError&) {
  } catch (const msl::robot_description::DescriptionError&) {
  } catch (const msl::robot_sim::DatasetError&) {
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ds = msl::dataset;
  static const std::filesystem::path root = msl::fuzz::scratch_folder() / "dataset";
  const auto parts = msl::fuzz::sections(std::string(reinterpret_cast<const char*>(data), size), "=====");
  for (std::size_t i = 0; i < std::size(kFiles); ++i) {
    const bool present = i < parts.size() && parts[i] != "-";
    msl::fuzz::put_file(root / kFiles[i], present ? &parts[i] : nullptr);
  }
  const std::string r = root.string();
  std::error_code ec;
  for (const char* robot : {"robot1", "robot2"}) std::filesystem::create_directories(root / robot, ec);
  expect_own_errors([&] { (void)ds::read_images(r); });
  expect_own_errors([&] { (void)ds::read_imu(r); });
  expect_own_errors([&] { (void)ds::read_joints(r); });
  expect_own_errors([&] { (void)ds::read_ball_truth(r, 0); });
  expect_own_errors([&] { (void)ds::read_robot_truth(r); });
  expect_own_errors([&] { (void)ds::ball_truth_count(r); });
  expect_own_errors([&] { (void)ds::epoch(r); });
  expect_own_errors([&] { (void)msl::robot_description::read_dataset_description(r); });
  expect_own_errors([&] { (void)msl::robot_sim::load_robot_dataset(r); });
  expect_own_errors([&] { (void)ds::read_team(r); });
  return 0;
}
