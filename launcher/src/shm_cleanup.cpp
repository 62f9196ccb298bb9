#include "msl/launcher/shm_cleanup.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <regex>
#include <vector>

namespace msl::launcher {

namespace {

// True when somebody holds the lock (the owner is alive); false when we could take it.
bool locked(const std::filesystem::path& lock_file) {
  const int fd = ::open(lock_file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return true;  // unreadable: not ours to judge
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);  // releases the lock if we took it
  return held;
}

}  // namespace

ShmCleanup clean_zombie_shm(const std::string& dir, std::chrono::seconds min_age) {
  namespace fs = std::filesystem;
  static const std::regex segment_lock("^fastrtps_[0-9a-f]{16}_el$");
  ShmCleanup out;
  std::error_code ec;
  std::vector<fs::path> locks;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, segment_lock)) locks.push_back(e.path());
  }
  const auto now = fs::file_time_type::clock::now();
  for (const auto& lock : locks) {
    const auto written = fs::last_write_time(lock, ec);
    if (ec || now - written < min_age) continue;
    if (locked(lock)) {
      ++out.in_use;
      continue;
    }
    const std::string name = lock.filename().string();
    fs::remove(lock.parent_path() / name.substr(0, name.size() - 3), ec);
    fs::remove(lock, ec);
    ++out.segments_removed;
  }
  return out;
}

}  // namespace msl::launcher
