#include "msl/launcher/shm_cleanup.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <vector>

namespace msl::launcher {

namespace {

// "fastrtps_" + 16 hex digits + "_el": a segment's lock file; "fastrtps_port" + digits + "_el": a port's.
bool is_segment_lock(const std::string& name) {
  const std::string prefix = "fastrtps_", suffix = "_el";
  if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;
  const auto first = name.begin() + static_cast<std::ptrdiff_t>(prefix.size());
  const auto last = name.end() - static_cast<std::ptrdiff_t>(suffix.size());
  const std::string port = "port";
  if (name.compare(prefix.size(), port.size(), port) == 0)
    return last - first > static_cast<std::ptrdiff_t>(port.size()) &&
           std::all_of(first + static_cast<std::ptrdiff_t>(port.size()), last,
                       [](unsigned char c) { return std::isdigit(c); });
  return last - first == 16 &&
         std::all_of(first, last, [](unsigned char c) { return std::isdigit(c) || (c >= 'a' && c <= 'f'); });
}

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
  ShmCleanup out;
  std::error_code ec;
  std::vector<fs::path> locks;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (is_segment_lock(name)) locks.push_back(e.path());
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
