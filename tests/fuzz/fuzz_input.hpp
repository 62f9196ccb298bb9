// Reads typed values off a fuzz input, front to back; past the end every value is zero / empty, so a target
// never reads out of bounds and every prefix of an input is an input too.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

namespace msl::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  template <typename T>
  T take() {
    T v{};
    const std::size_t n = sizeof(T) < remaining() ? sizeof(T) : remaining();
    if (n > 0) std::memcpy(&v, data_ + at_, n);
    at_ += n;
    return v;
  }
  /// A double that is usually ordinary: a byte picks NaN, +-inf, a huge or tiny value, or a value in
  /// [lo, hi] from the next two bytes; else the next 8 bytes as they are.
  double number(double lo, double hi) {
    const auto kind = take<std::uint8_t>();
    switch (kind % 16) {
      case 0:
        return std::numeric_limits<double>::quiet_NaN();
      case 1:
        return std::numeric_limits<double>::infinity();
      case 2:
        return -std::numeric_limits<double>::infinity();
      case 3:
        return (kind & 0x10) ? 1e300 : -1e300;
      case 4:
        return take<double>();
      default:
        return lo + (hi - lo) * take<std::uint16_t>() / 65535.0;
    }
  }
  /// Up to max_size bytes.
  std::string bytes(std::size_t max_size) {
    const std::size_t n = std::min<std::size_t>(take<std::uint16_t>() % (max_size + 1), remaining());
    std::string s(reinterpret_cast<const char*>(data_ + at_), n);
    at_ += n;
    return s;
  }
  std::size_t remaining() const { return size_ - at_; }
  bool empty() const { return at_ >= size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

/// The parts of text between separator lines ("\n" + sep + "\n"), in order.
inline std::vector<std::string> sections(const std::string& text, const std::string& sep) {
  std::vector<std::string> out;
  const std::string mark = "\n" + sep + "\n";
  std::size_t at = 0;
  while (true) {
    const auto end = text.find(mark, at);
    out.push_back(text.substr(at, end == std::string::npos ? std::string::npos : end - at));
    if (end == std::string::npos) return out;
    at = end + mark.size();
  }
}

/// A folder of this process for the files a target writes (removed at exit by the OS's tmp cleaner or the
/// next run of the same pid; the targets overwrite what they use).
inline std::filesystem::path scratch_folder() {
  const auto dir = std::filesystem::temp_directory_path() / ("msl_fuzz_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes text to path (parents created); an absent text (nullptr) removes the file.
inline void put_file(const std::filesystem::path& path, const std::string* text) {
  std::error_code ec;
  if (!text) {
    std::filesystem::remove(path, ec);
    return;
  }
  std::filesystem::create_directories(path.parent_path(), ec);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << *text;
}

}  // namespace msl::fuzz
