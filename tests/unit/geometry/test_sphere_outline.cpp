// The outline circle of a sphere's cone and its inverse, on a 640x480 f = 554 px camera with the shipped
// robots' distortion (k1 -0.05, k2 0.01); spheres of radius 0.11 m from 1.2 to 12 m, anywhere in the image.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "msl/geometry/sphere_outline.hpp"

namespace msl::geometry {
namespace {

PinholeCamera robot_camera() {
  return PinholeCamera(CameraIntrinsics{}, RadTanDistortion{-0.05, 0.01, 0, 0, 0});
}

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

TEST(SphereOutline, OnTheAxisTheCircleIsCentredWithRadiusFTan) {
  const PinholeCamera camera(CameraIntrinsics{}, RadTanDistortion{});
  const auto c = cone_outline_circle(camera, Eigen::Vector3d::UnitZ(), 0.05);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->u, 320.0, 1e-9);
  EXPECT_NEAR(c->v, 240.0, 1e-9);
  EXPECT_NEAR(c->radius, 554.0 * std::tan(0.05), 1e-9);
  EXPECT_FALSE(cone_outline_circle(camera, Eigen::Vector3d::UnitX(), 0.05));  // half behind the camera
}

// GIVEN spheres anywhere in the image (seed 7) WHEN their outline circle is inverted THEN the cone comes back
// to 1e-6 rad, where the ray through the circle's centre misses the sphere's centre by up to milliradians
// close to the camera and off the axis.
TEST(SphereOutline, TheInverseFindsTheSpheresCentreWhereTheCircleCentreMissesIt) {
  const PinholeCamera camera = robot_camera();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double worst_axis = 0.0, worst_alpha = 0.0, worst_naive_close = 0.0, worst_naive_far = 0.0;
  int n = 0;
  while (n < 400) {
    const double d = 1.2 + 10.8 * u01(rng);
    const auto ray = camera.pixel_to_ray(Eigen::Vector2d(20 + 600 * u01(rng), 20 + 440 * u01(rng)));
    ASSERT_TRUE(ray);
    const Eigen::Vector3d axis = ray->normalized();
    const double alpha = std::asin(0.11 / d);
    const auto circle = cone_outline_circle(camera, axis, alpha);
    ASSERT_TRUE(circle);
    if (!camera.in_image(Eigen::Vector2d(circle->u, circle->v), circle->radius)) continue;
    ++n;
    const auto cone = cone_of_outline_circle(camera, *circle);
    ASSERT_TRUE(cone);
    worst_axis = std::max(worst_axis, angle(cone->axis, axis));
    worst_alpha = std::max(worst_alpha, std::abs(cone->half_angle_rad - alpha));
    const double naive = angle(*camera.pixel_to_ray(Eigen::Vector2d(circle->u, circle->v)), axis);
    (d < 3.0 ? worst_naive_close : worst_naive_far) =
        std::max(d < 3.0 ? worst_naive_close : worst_naive_far, naive);
  }
  std::printf(
      "sphere outline inverse: axis %.2e rad, half-angle %.2e rad; circle centre ray off by up to %.2f "
      "mrad under 3 m, %.2f mrad beyond\n",
      worst_axis, worst_alpha, 1e3 * worst_naive_close, 1e3 * worst_naive_far);
  EXPECT_LT(worst_axis, 1e-6);
  EXPECT_LT(worst_alpha, 1e-6);
  EXPECT_GT(worst_naive_close, 1e-3);  // what the inverse is for
}

TEST(SphereOutline, TheInverseRejectsWhatItCannotInvert) {
  const PinholeCamera camera = robot_camera();
  EXPECT_FALSE(cone_of_outline_circle(camera, ImageCircle{320, 240, 0.0}));
  EXPECT_FALSE(cone_of_outline_circle(camera, ImageCircle{320, 240, -3.0}));
  EXPECT_FALSE(cone_of_outline_circle(camera, ImageCircle{std::nan(""), 240, 8.0}));
  EXPECT_FALSE(cone_of_outline_circle(camera, ImageCircle{320, 240, 1e7}));
  EXPECT_TRUE(cone_of_outline_circle(camera, ImageCircle{320, 240, 8.0}));
}

}  // namespace
}  // namespace msl::geometry
