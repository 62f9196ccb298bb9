// Camera sources without DDS: dataset folder (with a corrupt PNG), synthetic stamps, calibration files,
// startup errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "msl/camera_driver/camera_driver.hpp"
#include "msl/scene/dataset_export.hpp"

namespace cd = msl::camera_driver;
namespace fs = std::filesystem;

TEST(DatasetSource, ReadsFramesSkipsCorruptPngAndLoadsSensorYaml) {
  const fs::path dir = fs::temp_directory_path() / "msl_camera_driver_dataset_test";
  fs::remove_all(dir);
  const msl::scene::SceneSimulator sim(
      msl::scene::load_scenario(std::string(MSL_SCENARIO_DIR) + "/keeper_lob.yaml"));
  msl::scene::export_dataset(sim, dir.string(), 0.2, 5'000'000'000);
  // Corrupt the third image.
  std::ofstream((dir / "cam0/data/5066666667.png").string(), std::ios::trunc) << "not a png";
  auto src = cd::make_dataset_source(dir.string());
  ASSERT_TRUE(src->calibration());
  EXPECT_DOUBLE_EQ(src->calibration()->fx, 554.0);
  EXPECT_DOUBLE_EQ(src->calibration()->distortion[0], -0.05);
  int frames = 0, skipped = 0;
  cd::Frame f;
  std::vector<msl::TimeNs> stamps;
  for (;;) {
    const auto r = src->read(0, &f);
    if (r.status == cd::ReadStatus::kEnd) break;
    if (r.status == cd::ReadStatus::kSkipped) {
      ++skipped;
      EXPECT_NE(r.message.find("5066666667.png"), std::string::npos);
      continue;
    }
    ASSERT_EQ(r.status, cd::ReadStatus::kFrame);
    ASSERT_EQ(f.bgr.type(), CV_8UC3);
    stamps.push_back(f.stamp);
    ++frames;
  }
  EXPECT_EQ(frames, 5);
  EXPECT_EQ(skipped, 1);
  EXPECT_EQ(stamps.front(), 5'000'000'000);
  EXPECT_EQ(stamps.back(), 5'166'666'667);
  fs::remove_all(dir);
}

TEST(SyntheticSource, StampsFollowTimeZero) {
  auto src = cd::make_synthetic_source(std::string(MSL_SCENARIO_DIR) + "/moving_lob.yaml", 1'000'000'000'000);
  cd::Frame f;
  ASSERT_EQ(src->read(0, &f).status, cd::ReadStatus::kFrame);
  EXPECT_EQ(f.stamp, 1'000'000'000'000);
  src->skip();
  EXPECT_EQ(*src->next_stamp(), 1'000'000'000'000 + 66'666'667);
  ASSERT_EQ(src->read(0, &f).status, cd::ReadStatus::kFrame);
  EXPECT_EQ(f.index, 2u);
  EXPECT_EQ(f.bgr.cols, 640);
}

TEST(Calibration, OpenCvYamlAndStartupErrors) {
  const fs::path p = fs::temp_directory_path() / "msl_camera_driver_calib.yaml";
  {
    cv::FileStorage fsw(p.string(), cv::FileStorage::WRITE);
    fsw << "image_width" << 640 << "image_height" << 480;
    fsw << "camera_matrix" << (cv::Mat_<double>(3, 3) << 500, 0, 321, 0, 501, 239, 0, 0, 1);
    fsw << "distortion_coefficients" << (cv::Mat_<double>(1, 5) << -0.1, 0.02, 0.001, 0.002, 0.0);
  }
  const auto c = cd::load_opencv_calibration(p.string());
  EXPECT_DOUBLE_EQ(c.fx, 500);
  EXPECT_DOUBLE_EQ(c.cy, 239);
  EXPECT_DOUBLE_EQ(c.distortion[3], 0.002);
  fs::remove(p);
  EXPECT_THROW(cd::load_opencv_calibration("/nonexistent.yaml"), cd::SourceError);
  EXPECT_THROW(cd::make_dataset_source("/nonexistent"), cd::SourceError);
  EXPECT_THROW(cd::make_video_source("/nonexistent.mp4", "", 30, 0), cd::SourceError);
  EXPECT_THROW(cd::make_v4l2_source("/dev/video_missing", 640, 480, 30, 0), cd::SourceError);
  EXPECT_THROW(cd::make_synthetic_source("/nonexistent.yaml", 0), cd::SourceError);
}
