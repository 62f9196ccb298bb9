#include "msl/recorder/byte_sink.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace msl::recorder {

std::unique_ptr<FileSink> FileSink::create(const std::string& path, std::string* error) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (error) *error = "cannot create " + path + ": " + std::strerror(errno);
    return nullptr;
  }
  return std::unique_ptr<FileSink>(new FileSink(fd, path));
}

FileSink::~FileSink() { close(); }

bool FileSink::fail(const char* what) {
  error_ = std::string(what) + " " + path_ + " failed: " + std::strerror(errno);
  return false;
}

bool FileSink::write(const void* data, std::size_t size) {
  if (fd_ < 0) {
    error_ = "write to closed file " + path_;
    return false;
  }
  const auto* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd_, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("write to");
    }
    if (n == 0) {
      errno = ENOSPC;
      return fail("write to");
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool FileSink::sync() { return fd_ >= 0 && (::fdatasync(fd_) == 0 || fail("fdatasync of")); }

bool FileSink::truncate(std::uint64_t size) {
  if (fd_ < 0) return false;
  if (::ftruncate(fd_, static_cast<off_t>(size)) != 0) return fail("truncate of");
  return ::lseek(fd_, static_cast<off_t>(size), SEEK_SET) >= 0 || fail("seek in");
}

bool FileSink::close() {
  if (fd_ < 0) return true;
  const int rc = ::close(fd_);
  fd_ = -1;
  return rc == 0 || fail("close of");
}

bool MemorySink::write(const void* data, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  if (out_->size() + size > fail_after_) {
    // A full disk accepts a partial write, then refuses.
    out_->insert(out_->end(), p, p + (fail_after_ - std::min<std::uint64_t>(fail_after_, out_->size())));
    error_ = "write to " + name_ + " failed: " + std::strerror(ENOSPC);
    return false;
  }
  out_->insert(out_->end(), p, p + size);
  return true;
}

bool MemorySink::truncate(std::uint64_t size) {
  if (size < out_->size()) out_->resize(size);
  return true;
}

}  // namespace msl::recorder
