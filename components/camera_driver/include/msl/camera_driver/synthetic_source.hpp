// The simulator's camera: a scenario rendered into frames. Its own library (msl_camera_synthetic), linked
// only by the camera driver executable, so the production cores never carry the scene and renderer code.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "msl/camera_driver/camera_driver.hpp"

namespace msl::camera_driver {

/// Thrown when `cancelled` turned true while the scenario was being rendered at start.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

/// Synthetic renderer on a scenario file: frame k is stamped time_zero + k / rate (scenario time zero). When
/// all frames fit in prerender_max_bytes they are rendered here, at construction (the same images), so that
/// streaming takes no renderer CPU, as a camera's own hardware; otherwise each read() renders its frame.
/// `cancelled` is polled between prerendered frames (a SIGINT during start-up). A source started at
/// `start_ns` after time zero (a respawned camera) begins with the first frame stamped after it and renders
/// live: prerendering the rest would keep it dark for seconds.
std::unique_ptr<FrameSource> make_synthetic_source(const std::string& scenario_path, TimeNs time_zero_ns,
                                                   std::size_t prerender_max_bytes = 0,
                                                   const std::function<bool()>& cancelled = {},
                                                   std::optional<TimeNs> start_ns = std::nullopt);

}  // namespace msl::camera_driver
