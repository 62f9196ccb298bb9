// libFuzzer: camera models from outside. The first byte picks the input: a CameraInfo's fields as a node
// receives them (geometry::camera_from_info, then the accepted model projects, undistorts and casts rays on
// fuzzed points: never a non-finite result it calls valid), or the text of a DATASET.md cam0/sensor.yaml read
// by the camera driver, or of an OpenCV calibration YAML (read with yaml-cpp): a model or a SourceError /
// DescriptionError. OpenCV XML calibration files are left out: OpenCV 4.6's FileStorage itself crashed (null
// dereference, length_error, gigabyte allocations; checked for in load_opencv_calibration) and looped
// forever on a 136-byte file, which no check of ours can stop (why YAML no longer goes through it).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "msl/camera_driver/camera_driver.hpp"
#include "msl/geometry/camera_model.hpp"
#include "msl/robot_description/robot_description.hpp"

namespace {

void check_finite(bool ok) {
  if (!ok) std::abort();
}

void exercise(const msl::geometry::PinholeCamera& camera, msl::fuzz::FuzzInput& in) {
  for (int i = 0; i < 4 && !in.empty(); ++i) {
    // One value per statement: the order of constructor arguments is the compiler's.
    Eigen::Vector2d pixel;
    pixel.x() = in.number(-2000, 2000);
    pixel.y() = in.number(-2000, 2000);
    if (const auto n = camera.undistort_normalized(pixel)) check_finite(n->allFinite());
    if (const auto ray = camera.pixel_to_ray(pixel)) check_finite(ray->allFinite());
    Eigen::Vector3d p;
    p.x() = in.number(-50, 50);
    p.y() = in.number(-50, 50);
    p.z() = in.number(-1, 50);
    if (const auto px = camera.project(p)) check_finite(px->allFinite());
    (void)camera.in_image(pixel, in.number(-10, 10));
  }
}

void from_fields(msl::fuzz::FuzzInput& in) {
  const auto width = in.take<std::uint32_t>() % 2 ? 640u : in.take<std::uint32_t>();
  const auto height = in.take<std::uint32_t>() % 2 ? 480u : in.take<std::uint32_t>();
  std::array<double, 9> k{};
  for (double& v : k) v = in.number(-1000, 1000);
  std::vector<double> d(in.take<std::uint8_t>() % 16);
  for (double& v : d) v = in.number(-2, 2);
  static const char* const kModels[] = {"plumb_bob", "", "rational_polynomial", "equidistant"};
  const auto pick = in.take<std::uint8_t>();
  const std::string model = pick < 4 ? kModels[pick] : in.bytes(32);
  const auto result = msl::geometry::camera_from_info(width, height, k, d, model);
  if (result.camera) exercise(*result.camera, in);
}

void from_file(std::uint8_t kind, const std::string& text) {
  static const std::filesystem::path dir = msl::fuzz::scratch_folder();
  const auto path = (dir / (kind == 1   ? "calibration.yaml"
                            : kind == 2 ? "calibration.xml"
                                        : "sensor.yaml"))
                        .string();
  msl::fuzz::put_file(path, &text);
  try {
    const auto c = kind == 3 ? msl::camera_driver::load_euroc_camera_yaml(path)
                             : msl::camera_driver::load_opencv_calibration(path);
    check_finite(std::isfinite(c.fx) && std::isfinite(c.fy) && std::isfinite(c.cx) && std::isfinite(c.cy));
    for (const double v : c.distortion) check_finite(std::isfinite(v));
  } catch (const msl::camera_driver::SourceError&) {
  }
  try {
    (void)msl::robot_description::read_camera_sensor_yaml(path);
  } catch (const msl::robot_description::DescriptionError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // 0 and 2: CameraInfo fields; 1: OpenCV calibration YAML; 3: sensor.yaml.
  const std::uint8_t kind = data[0] % 4 == 2 ? 0 : data[0] % 4;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  const auto first = text.find_first_not_of(" \t\r\n");
  if (kind == 1 && first != std::string::npos && text[first] == '<') return 0;  // XML: OpenCV's parser
  if (kind == 0) {
    msl::fuzz::FuzzInput in(data + 1, size - 1);
    from_fields(in);
  } else {
    from_file(kind, text);
  }
  return 0;
}
