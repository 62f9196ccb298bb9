// Where an MCAP writer's bytes go: a file created exclusively (never overwritten), or memory for tests.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace msl::recorder {

/// An append-only byte destination. After a failed write the sink keeps what it had accepted before.
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  /// Appends all `size` bytes; false on failure, with the reason in error().
  virtual bool write(const void* data, std::size_t size) = 0;
  /// Makes the bytes durable beyond the process (the OS has them after write(); this asks the disk too).
  virtual bool sync() = 0;
  /// Cuts the sink back to `size` bytes (drops a partly written tail after an error).
  virtual bool truncate(std::uint64_t size) = 0;
  virtual bool close() = 0;
  virtual const std::string& error() const = 0;
  /// Name for messages (the file path).
  virtual const std::string& name() const = 0;
};

/// A file opened with O_CREAT|O_EXCL: creating it fails when `path` exists. Unbuffered: every write() is a
/// system call, so whatever write() accepted survives a SIGKILL of the process.
class FileSink : public ByteSink {
 public:
  /// nullptr and `*error` set when the file cannot be created (exists, no such folder, permissions).
  static std::unique_ptr<FileSink> create(const std::string& path, std::string* error);
  ~FileSink() override;
  bool write(const void* data, std::size_t size) override;
  bool sync() override;
  bool truncate(std::uint64_t size) override;
  bool close() override;
  const std::string& error() const override { return error_; }
  const std::string& name() const override { return path_; }

 private:
  FileSink(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  bool fail(const char* what);
  int fd_;
  std::string path_;
  std::string error_;
};

/// Bytes in memory; `fail_after_bytes` simulates a full disk (ENOSPC) once that many bytes were accepted.
class MemorySink : public ByteSink {
 public:
  explicit MemorySink(std::vector<std::uint8_t>* out, std::uint64_t fail_after_bytes = UINT64_MAX,
                      std::string name = "memory")
      : out_(out), fail_after_(fail_after_bytes), name_(std::move(name)) {}
  bool write(const void* data, std::size_t size) override;
  bool sync() override { return true; }
  bool truncate(std::uint64_t size) override;
  bool close() override { return true; }
  const std::string& error() const override { return error_; }
  const std::string& name() const override { return name_; }

 private:
  std::vector<std::uint8_t>* out_;
  std::uint64_t fail_after_;
  std::string name_;
  std::string error_;
};

}  // namespace msl::recorder
