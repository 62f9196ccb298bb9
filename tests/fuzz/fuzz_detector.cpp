// libFuzzer: the ball detector on arbitrary sensor_msgs/Image fields (size, step, encoding, bytes), as the
// node receives them: image_from_buffer checks them, detect() runs with and without a camera model. A flag
// byte can tile the input's bytes over the whole image, so small inputs still make full-size pictures. Every
// candidate reported has finite fields.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "msl/ball_detector/ball_detector.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace bd = msl::ball_detector;
  msl::fuzz::FuzzInput in(data, size);
  const auto flags = in.take<std::uint8_t>();
  const std::uint32_t width = in.take<std::uint16_t>() % 1025;
  const std::uint32_t height = in.take<std::uint16_t>() % 1025;
  static const char* const kEncodings[] = {"bgr8", "rgb8", "mono8", "bgra8", "16UC1", ""};
  const auto pick = in.take<std::uint8_t>();
  const std::string encoding = pick < 6 ? kEncodings[pick] : in.bytes(16);
  const std::uint32_t channels = encoding == "mono8" ? 1 : encoding == "bgra8" ? 4 : 3;
  const std::uint32_t extra_step = in.take<std::uint8_t>();
  const std::uint32_t step = (flags & 2) ? in.take<std::uint32_t>() : width * channels + (extra_step % 8);
  std::vector<std::uint8_t> bytes(data + (size - in.remaining()), data + size);
  if ((flags & 1) && !bytes.empty()) {
    const std::size_t full = static_cast<std::size_t>(step) * height;
    if (full <= (std::size_t{1} << 24)) {
      std::vector<std::uint8_t> tiled(full);
      for (std::size_t i = 0; i < full; ++i) tiled[i] = bytes[i % bytes.size()];
      bytes.swap(tiled);
    }
  }
  const bd::ImageInput image =
      bd::image_from_buffer(width, height, step, encoding, bytes.data(), bytes.size());
  if (image.status != bd::ImageStatus::kOk) return 0;
  bd::DetectorParams params;
  bd::BallDetector detector =
      (flags & 4) ? bd::BallDetector(params, msl::geometry::PinholeCamera(
                                                 msl::geometry::CameraIntrinsics{
                                                     500, 500, width / 2.0, height / 2.0,
                                                     static_cast<int>(width), static_cast<int>(height)},
                                                 msl::geometry::RadTanDistortion{-0.2, 0.05, 0, 0, 0}))
                  : bd::BallDetector(params);
  const bd::DetectionResult result = detector.detect(image.bgr);
  for (const auto& c : result.candidates) {
    if (!(std::isfinite(c.u) && std::isfinite(c.v) && std::isfinite(c.radius) &&
          std::isfinite(c.centre_sigma) && std::isfinite(c.radius_sigma) && std::isfinite(c.score))) {
      std::abort();
    }
  }
  return 0;
}
