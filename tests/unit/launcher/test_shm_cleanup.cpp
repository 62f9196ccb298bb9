// Zombie Fast DDS segments and ports in a shared-memory folder: removed when nobody holds their lock, kept
// while somebody does or while they are new.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "msl/launcher/shm_cleanup.hpp"

namespace fs = std::filesystem;

namespace {

void make_segment(const fs::path& dir, const std::string& id, bool old) {
  for (const std::string& name : {"fastrtps_" + id, "fastrtps_" + id + "_el"}) {
    std::ofstream(dir / name) << "";
    if (old) fs::last_write_time(dir / name, fs::file_time_type::clock::now() - std::chrono::seconds(30));
  }
}

TEST(ShmCleanup, RemovesSegmentsWhoseOwnerIsGoneOnly) {
  const fs::path dir = fs::path(::testing::TempDir()) / "msl_shm_cleanup";
  fs::remove_all(dir);
  fs::create_directories(dir);
  make_segment(dir, "00000000000000aa", true);     // owner gone
  make_segment(dir, "00000000000000bb", true);     // owner alive: we hold its lock
  make_segment(dir, "00000000000000cc", false);    // just created, lock not taken yet
  std::ofstream(dir / "fastrtps_port7411") << "";  // a port without a lock file: not Fast DDS's doing
  make_segment(dir, "port7413", true);             // a dead listener's port
  std::ofstream(dir / "other_file_el") << "";
  const int held = ::open((dir / "fastrtps_00000000000000bb_el").c_str(), O_RDONLY);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);

  const auto result = msl::launcher::clean_zombie_shm(dir.string());
  EXPECT_EQ(result.segments_removed, 2u);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7413"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7413_el"));
  EXPECT_EQ(result.in_use, 1u);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_00000000000000aa"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_00000000000000aa_el"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_00000000000000bb"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_00000000000000cc"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_port7411"));
  EXPECT_TRUE(fs::exists(dir / "other_file_el"));

  ::close(held);  // the owner exits
  EXPECT_EQ(msl::launcher::clean_zombie_shm(dir.string()).segments_removed, 1u);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_00000000000000bb"));
  EXPECT_EQ(msl::launcher::clean_zombie_shm(dir.string(), std::chrono::seconds(0)).segments_removed, 1u);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_00000000000000cc_el"));
  fs::remove_all(dir);
}

}  // namespace
