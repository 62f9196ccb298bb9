// Camera sources without DDS: dataset folder (with a corrupt PNG), synthetic stamps, calibration files,
// startup errors, video files (written with OpenCV's MJPG encoder: stamps, truncation, corrupt files).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include <opencv2/videoio.hpp>

#include "msl/camera_driver/camera_driver.hpp"
#include "msl/camera_driver/synthetic_source.hpp"
#include "msl/scene/dataset_export.hpp"
#include "msl/scene/renderer.hpp"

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

// A camera respawned after time zero starts where the scenario is, at once (no prerender of the rest).
TEST(SyntheticSource, ALateStartBeginsAfterItsStartTime) {
  const msl::TimeNs t0 = 1'000'000'000'000;
  int polls = 0;
  auto src = cd::make_synthetic_source(
      std::string(MSL_SCENARIO_DIR) + "/moving_lob.yaml", t0, 1u << 30, [&polls] { return ++polls > 1000; },
      t0 + 1'010'000'000);
  EXPECT_EQ(polls, 0);
  EXPECT_EQ(*src->next_stamp(), t0 + 1'033'333'333);
  cd::Frame f;
  ASSERT_EQ(src->read(0, &f).status, cd::ReadStatus::kFrame);
  EXPECT_EQ(f.index, 31u);
  EXPECT_EQ(f.bgr.cols, 640);
}

TEST(SyntheticSource, PrerenderStopsWhenCancelled) {
  int polls = 0;
  EXPECT_THROW(cd::make_synthetic_source(std::string(MSL_SCENARIO_DIR) + "/keeper_lob.yaml", 0, 1u << 30,
                                         [&polls] { return ++polls > 3; }),
               cd::Cancelled);
  EXPECT_EQ(polls, 4);  // three frames rendered, then it stops instead of rendering the whole scenario
}

// Found by fuzz_camera_info: a node of the wrong kind threw cv::Exception past the loader, and a NaN
// focal length passed the "positive" check.
TEST(Calibration, MalformedOpenCvFilesAreSourceErrorsNamingTheFile) {
  const fs::path p = fs::temp_directory_path() / "msl_camera_driver_bad_calib.yaml";
  const auto error_of = [&](const std::string& text) -> std::string {
    std::ofstream(p) << text;
    try {
      cd::load_opencv_calibration(p.string());
    } catch (const cd::SourceError& e) {
      return e.what();
    }
    return "";
  };
  const std::string matrix = "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n  data: [";
  EXPECT_NE(error_of("%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n" + matrix +
                     ".nan, 0, 320, 0, 500, 240, 0, 0, 1]\n")
                .find(p.string() + ": image size and focal lengths must be positive"),
            std::string::npos);
  EXPECT_NE(error_of("%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n" + matrix +
                     "500, 0, .inf, 0, 500, 240, 0, 0, 1]\n")
                .find("not finite"),
            std::string::npos);
  EXPECT_NE(
      error_of("%YAML:1.0\n---\nimage_width: [1, 2]\n" + matrix + "500, 0, 320, 0, 500, 240, 0, 0, 1]\n")
          .find(p.string()),
      std::string::npos);
  EXPECT_NE(error_of("%YAML:1.0\n---\ncamera_matrix: 3\n").find(p.string()), std::string::npos);
  // Read with yaml-cpp (OpenCV's YAML parser looped forever on a 136-byte file): the reason, with the key.
  EXPECT_EQ(
      error_of("%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n"
               "  rows: 3\n  cols: 2\n  dt: d\n  data: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"),
      "calibration: " + p.string() + ": camera_matrix: rows x cols must equal the data's 9 values (9 to 9)");
  EXPECT_EQ(error_of("%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"),
            "calibration: " + p.string() + ": no camera_matrix");
  EXPECT_NE(error_of("%YAML:1.0\n---\nimage_width: [640\n").find(": cannot parse: "), std::string::npos);
  EXPECT_EQ(error_of("%YAML:1.0\n---\n- 1\n"),
            "calibration: " + p.string() + ": not a YAML map of calibration keys");
  fs::remove(p);
}

TEST(Calibration, OpenCvXmlStillLoads) {
  const fs::path p = fs::temp_directory_path() / "msl_camera_driver_calib.xml";
  {
    cv::FileStorage fsw(p.string(), cv::FileStorage::WRITE);
    fsw << "image_width" << 640 << "image_height" << 480;
    fsw << "camera_matrix" << (cv::Mat_<double>(3, 3) << 510, 0, 322, 0, 511, 238, 0, 0, 1);
    fsw << "distortion_coefficients" << (cv::Mat_<double>(1, 5) << -0.2, 0.03, 0.0, 0.001, 0.0);
  }
  const auto c = cd::load_opencv_calibration(p.string());
  EXPECT_DOUBLE_EQ(c.fx, 510);
  EXPECT_DOUBLE_EQ(c.cx, 322);
  EXPECT_DOUBLE_EQ(c.distortion[0], -0.2);
  fs::remove(p);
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

namespace {

// Writes `n` rendered keeper_lob frames as MJPG in AVI with OpenCV's built-in encoder (no external codec),
// and a timestamps file with `stamps` lines (irregular, so they cannot come from the frame rate).
struct VideoFixture {
  fs::path dir, video, stamps;
  std::vector<msl::TimeNs> t;
  VideoFixture(const std::string& name, int n, int stamp_lines) {
    dir = fs::temp_directory_path() / ("msl_camera_driver_video_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    video = dir / "clip.avi";
    stamps = dir / "stamps.txt";
    const msl::scene::SceneSimulator sim(
        msl::scene::load_scenario(std::string(MSL_SCENARIO_DIR) + "/keeper_lob.yaml"));
    const msl::scene::Renderer renderer(sim);
    cv::VideoWriter w(video.string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0,
                      {640, 480});
    EXPECT_TRUE(w.isOpened());
    for (int k = 0; k < n; ++k) w.write(renderer.render_frame(k).bgr);
    w.release();
    std::ofstream out(stamps);
    out << "# stamps [ns]\n";
    for (int k = 0; k < stamp_lines; ++k) {
      t.push_back(1'700'000'000'000'000'000 + k * 33'000'000LL + (k % 3) * 1'234'567LL);
      out << t.back() << "\n";
    }
  }
  ~VideoFixture() { fs::remove_all(dir); }
};

// Reads a source to its end; returns the frames' stamps and the final result.
cd::ReadResult drain(cd::FrameSource& src, std::vector<msl::TimeNs>* stamps) {
  cd::Frame f;
  for (;;) {
    const auto r = src.read(0, &f);
    if (r.status != cd::ReadStatus::kFrame) return r;
    EXPECT_EQ(f.bgr.type(), CV_8UC3);
    EXPECT_EQ(f.bgr.cols, 640);
    EXPECT_EQ(f.bgr.rows, 480);
    stamps->push_back(f.stamp);
  }
}

}  // namespace

TEST(VideoSource, FramesCarryTheTimestampsFileStamps) {
  const VideoFixture v("ok", 12, 12);
  auto src = cd::make_video_source(v.video.string(), v.stamps.string(), 30, 0);
  EXPECT_EQ(*src->next_stamp(), v.t[0]);
  std::vector<msl::TimeNs> got;
  const auto r = drain(*src, &got);
  EXPECT_EQ(r.status, cd::ReadStatus::kEnd) << r.message;
  EXPECT_EQ(got, v.t);
  EXPECT_FALSE(src->next_stamp());
}

TEST(VideoSource, WithoutTimestampsFramesFollowTheFrameRate) {
  const VideoFixture v("fps", 4, 0);
  auto src = cd::make_video_source(v.video.string(), "", 10, 5'000'000'000);
  std::vector<msl::TimeNs> got;
  EXPECT_EQ(drain(*src, &got).status, cd::ReadStatus::kEnd);
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0], 5'000'000'000);
  EXPECT_EQ(got[3], 5'100'000'000);  // 30 fps from the file, not the 10 fps fallback
}

TEST(VideoSource, FewerTimestampsThanFramesIsAStartupError) {
  const VideoFixture v("short_stamps", 12, 9);
  try {
    cd::make_video_source(v.video.string(), v.stamps.string(), 30, 0);
    FAIL() << "accepted 9 timestamps for 12 frames";
  } catch (const cd::SourceError& e) {
    EXPECT_NE(std::string(e.what()).find("has 9 timestamps but"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("has 12 frames"), std::string::npos) << e.what();
  }
}

TEST(VideoSource, MoreTimestampsThanFramesIsATruncatedVideo) {
  const VideoFixture v("long_stamps", 6, 8);
  auto src = cd::make_video_source(v.video.string(), v.stamps.string(), 30, 0);
  std::vector<msl::TimeNs> got;
  const auto r = drain(*src, &got);
  EXPECT_EQ(r.status, cd::ReadStatus::kFailed);
  EXPECT_NE(r.message.find("ended after 6 frames but"), std::string::npos) << r.message;
  EXPECT_EQ(got.size(), 6u);
  EXPECT_EQ(src->read(0, nullptr).status, cd::ReadStatus::kFailed);  // stays failed
}

TEST(VideoSource, TruncatedVideoFailsAtTheCut) {
  const VideoFixture v("truncated", 20, 20);
  const auto size = fs::file_size(v.video);
  fs::resize_file(v.video, size / 2);
  auto src = cd::make_video_source(v.video.string(), v.stamps.string(), 30, 0);
  std::vector<msl::TimeNs> got;
  const auto r = drain(*src, &got);
  EXPECT_EQ(r.status, cd::ReadStatus::kFailed);
  EXPECT_NE(r.message.find("truncated or corrupt"), std::string::npos) << r.message;
  EXPECT_GT(got.size(), 0u);
  EXPECT_LT(got.size(), 20u);
  // Without timestamps the container's frame count tells the same.
  auto bare = cd::make_video_source(v.video.string(), "", 30, 0);
  got.clear();
  const auto rb = drain(*bare, &got);
  EXPECT_EQ(rb.status, cd::ReadStatus::kFailed);
  EXPECT_NE(rb.message.find("of its 20 frames"), std::string::npos) << rb.message;
}

TEST(VideoSource, CorruptFilesAndBadTimestampsAreStartupErrors) {
  const VideoFixture v("corrupt", 3, 3);
  const auto expect_error = [](const std::function<void()>& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no error, expected '" << needle << "'";
    } catch (const cd::SourceError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const fs::path garbage = v.dir / "garbage.avi";
  std::ofstream(garbage.string()) << std::string(5000, 'x');
  expect_error([&] { cd::make_video_source(garbage.string(), "", 30, 0); }, "garbage.avi");
  const fs::path header_only = v.dir / "header_only.avi";
  fs::copy_file(v.video, header_only);
  fs::resize_file(header_only, 300);
  expect_error([&] { cd::make_video_source(header_only.string(), "", 30, 0); }, "header_only.avi");
  expect_error([&] { cd::make_video_source(v.video.string(), (v.dir / "none.txt").string(), 30, 0); },
               "cannot open timestamps file");
  const fs::path bad = v.dir / "bad.txt";
  std::ofstream(bad.string()) << "100\n200\n12x\n";
  expect_error([&] { cd::make_video_source(v.video.string(), bad.string(), 30, 0); },
               "bad.txt:3: bad timestamp");
  std::ofstream(bad.string(), std::ios::trunc) << "100\n300\n200\n";
  expect_error([&] { cd::make_video_source(v.video.string(), bad.string(), 30, 0); },
               "bad.txt:3: timestamp 200 does not increase");
}
