// Fast DDS shared-memory segments a killed process leaves behind, found and removed the way `fastdds shm
// clean` (Debian's fastdds-tools) does: a segment `fastrtps_<16 hex>` is in use while its owner holds an
// flock on its `_el` file. Without this every kill -9 or crash of a node left its segments (16 MB each, our
// node.shm_segment_bytes) in /dev/shm: 2.1 GB in 140 segments on this machine after the test suites. A dead
// participant's port (`fastrtps_port<N>`, 52 KB, its listener's lock free) goes too: a respawned process takes
// fresh ports (runtime::create_domain_participant), so nobody would reuse it.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace msl::launcher {

struct ShmCleanup {
  std::size_t segments_removed = 0;
  std::size_t in_use = 0;  ///< segments whose lock is held
};

/// Removes every zombie segment in `dir` (the segment file and its `_el` lock). A lock file younger than
/// `min_age` is left alone: a participant creates it before it takes the lock.
ShmCleanup clean_zombie_shm(const std::string& dir = "/dev/shm",
                            std::chrono::seconds min_age = std::chrono::seconds(2));

}  // namespace msl::launcher
