// Camera model against OpenCV (cv::projectPoints, cv::undistortPoints) on a 640x480 f = 554 px camera with
// distortion; random points with fixed seed 42.
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "msl/geometry/camera_model.hpp"

namespace msl::geometry {
namespace {

PinholeCamera test_camera() {
  CameraIntrinsics k;
  k.fx_px = 554.0;
  k.fy_px = 550.0;
  k.cx_px = 322.0;
  k.cy_px = 238.0;
  RadTanDistortion d{-0.25, 0.08, 0.001, -0.0015, -0.01};
  return PinholeCamera(k, d);
}

cv::Mat k_mat(const PinholeCamera& c) {
  const auto& k = c.intrinsics();
  return (cv::Mat_<double>(3, 3) << k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
}
cv::Mat d_mat(const PinholeCamera& c) {
  const auto& d = c.distortion();
  return (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
}

TEST(CameraModel, ProjectMatchesOpenCv) {
  const PinholeCamera cam = test_camera();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> xy(-0.5, 0.5), z(1.0, 10.0);
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < 200; ++i) {
    const double zz = z(rng);
    pts.emplace_back(xy(rng) * zz, xy(rng) * zz * 0.75, zz);
  }
  std::vector<cv::Point2d> ref;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k_mat(cam), d_mat(cam), ref);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto px = cam.project(Eigen::Vector3d(pts[i].x, pts[i].y, pts[i].z));
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(px->x(), ref[i].x, 1e-9);
    EXPECT_NEAR(px->y(), ref[i].y, 1e-9);
  }
}

TEST(CameraModel, UndistortMatchesOpenCvAndRoundTrips) {
  const PinholeCamera cam = test_camera();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 639.0), v(0.0, 479.0);
  std::vector<cv::Point2d> px;
  for (int i = 0; i < 300; ++i) {
    const double y = v(rng), x = u(rng);  // gcc's order of the arguments, the same under every compiler
    px.emplace_back(x, y);
  }
  std::vector<cv::Point2d> ref;
  cv::undistortPoints(px, ref, k_mat(cam), d_mat(cam), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-14));
  double max_err_px = 0.0;
  for (std::size_t i = 0; i < px.size(); ++i) {
    const auto xn = cam.undistort_normalized(Eigen::Vector2d(px[i].x, px[i].y));
    ASSERT_TRUE(xn.has_value());
    max_err_px = std::max(max_err_px, 554.0 * (*xn - Eigen::Vector2d(ref[i].x, ref[i].y)).norm());
    // Round trip through the distortion.
    const Eigen::Vector2d back = cam.distort_normalized(*xn);
    EXPECT_NEAR(554.0 * back.x() + 322.0, px[i].x, 1e-7);
    EXPECT_NEAR(550.0 * back.y() + 238.0, px[i].y, 1e-7);
  }
  EXPECT_LT(max_err_px, 1e-4);
}

TEST(CameraModel, DistortionJacobianMatchesFiniteDifferences) {
  const PinholeCamera cam = test_camera();
  const Eigen::Vector2d x(0.31, -0.22);
  Eigen::Matrix2d j;
  cam.distort_normalized(x, &j);
  for (int c = 0; c < 2; ++c) {
    Eigen::Vector2d h = Eigen::Vector2d::Zero();
    h[c] = 1e-6;
    const Eigen::Vector2d fd = (cam.distort_normalized(x + h) - cam.distort_normalized(x - h)) / 2e-6;
    EXPECT_NEAR((j.col(c) - fd).norm(), 0.0, 1e-8);
  }
}

TEST(CameraModel, RejectsBadInput) {
  const PinholeCamera cam = test_camera();
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0.0, 0.0, -1.0)).has_value());
  EXPECT_FALSE(cam.project(Eigen::Vector3d(NAN, 0.0, 1.0)).has_value());
  EXPECT_FALSE(cam.undistort_normalized(Eigen::Vector2d(NAN, 1.0)).has_value());
  EXPECT_TRUE(cam.in_image(Eigen::Vector2d(0.0, 0.0)));
  EXPECT_FALSE(cam.in_image(Eigen::Vector2d(640.0, 10.0)));
  const auto ray = cam.pixel_to_ray(Eigen::Vector2d(322.0, 238.0));
  ASSERT_TRUE(ray.has_value());
  EXPECT_NEAR((*ray - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
}

TEST(CameraFromInfo, AcceptsPlumbBobAndNamesEachBadField) {
  const std::array<double, 9> k{500, 0, 320, 0, 510, 240, 0, 0, 1};
  const std::vector<double> d{-0.1, 0.01, 0.001, 0.002, 0.0};
  const auto ok = camera_from_info(640, 480, k, d, "plumb_bob");
  ASSERT_TRUE(ok.camera) << ok.reason;
  EXPECT_EQ(ok.camera->intrinsics().fy_px, 510);
  EXPECT_EQ(ok.camera->intrinsics().cy_px, 240);
  EXPECT_EQ(ok.camera->distortion().p2, 0.002);
  EXPECT_TRUE(camera_from_info(640, 480, k, {}, "").camera);
  EXPECT_TRUE(camera_from_info(640, 480, k, {-0.1, 0.01, 0, 0, 0, 0, 0, 0}, "rational_polynomial").camera);

  auto bad_k = k;
  bad_k[2] = std::nan("");
  EXPECT_EQ(camera_from_info(640, 480, bad_k, d, "plumb_bob").reason, "K is not finite");
  bad_k = k;
  bad_k[4] = 0;
  EXPECT_EQ(camera_from_info(640, 480, bad_k, d, "plumb_bob").reason, "K has fx or fy <= 0");
  EXPECT_EQ(camera_from_info(0, 480, k, d, "plumb_bob").reason, "image size 0x480 outside 1..16384");
  EXPECT_FALSE(camera_from_info(640, 4000000000u, k, d, "plumb_bob").camera);
  EXPECT_EQ(camera_from_info(640, 480, k, d, "equidistant").reason,
            "distortion model 'equidistant' is not plumb_bob");
  EXPECT_EQ(camera_from_info(640, 480, k, {0, 0, 0, 0, std::numeric_limits<double>::infinity()}, "").reason,
            "D is not finite");
  EXPECT_FALSE(camera_from_info(640, 480, k, {0, 0, 0, 0, 0, 0.5}, "rational_polynomial").camera);
}

}  // namespace
}  // namespace msl::geometry
