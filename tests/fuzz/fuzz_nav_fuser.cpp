// libFuzzer: the nav fuser core on arbitrary IMU and joint streams (any stamps: repeated, backwards, jumps of
// years; NaN / inf / huge readings), with process, flush, reset and pose lookups in between. What it outputs
// is finite: a bad sample is dropped and counted, never fused.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "fuzz_input.hpp"
#include "msl/nav_fuser/nav_fuser.hpp"

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
void check_outputs(const std::vector<msl::nav_fuser::NavOutput>& out) {
  for (const auto& o : out) {
    check(o.state.allFinite() && o.covariance.allFinite());
    check(o.T_world_camera.translation.allFinite() && o.T_world_camera.rotation.coeffs().allFinite());
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace nf = msl::nav_fuser;
  msl::fuzz::FuzzInput in(data, size);
  nf::NavFuser fuser;
  std::vector<nf::NavOutput> out;
  msl::TimeNs t = 1'700'000'000'000'000'000;
  auto next_stamp = [&] {
    const auto how = in.take<std::uint8_t>();
    if (how % 8 == 0) return in.take<msl::TimeNs>();
    t += static_cast<msl::TimeNs>(in.take<std::int16_t>()) * 100'000;  // +-3.3 s in 0.1 ms steps
    return t;
  };
  for (int step = 0; step < 2000 && !in.empty(); ++step) {
    switch (in.take<std::uint8_t>() % 8) {
      case 0:
      case 1:
      case 2: {
        nf::ImuSample s;
        s.stamp = next_stamp();
        s.gyro_radps = {in.number(-1, 1), in.number(-1, 1), in.number(-20, 20)};
        s.accel_mps2 = {in.number(-20, 20), in.number(-20, 20), in.number(-20, 20)};
        (void)fuser.add_imu(s);
        break;
      }
      case 3:
      case 4: {
        nf::JointSample s;
        s.stamp = next_stamp();
        s.left_wheel_rad = in.number(-1e4, 1e4);
        s.right_wheel_rad = in.number(-1e4, 1e4);
        s.kicker_rad = in.number(-7, 7);
        (void)fuser.add_joints(s);
        break;
      }
      case 5:
        out.clear();
        fuser.process(&out);
        check_outputs(out);
        break;
      case 6: {
        const auto stamp = next_stamp();
        if (const auto pose = fuser.camera_history().lookup(stamp)) check(pose->translation.allFinite());
        break;
      }
      default:
        if (in.take<std::uint8_t>() == 0) {
          fuser.reset();
        } else {
          out.clear();
          fuser.flush(&out);
          check_outputs(out);
        }
    }
  }
  out.clear();
  fuser.flush(&out);
  check_outputs(out);
  return 0;
}
