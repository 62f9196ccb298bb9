// Child output to lines, and the `[name]` prefix that goes in front of each. DDS-free.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace msl::launcher {

/// Splits a byte stream into lines; keeps the unfinished tail until more arrives or finish().
class LineSplitter {
 public:
  /// A line longer than this is cut, so one process cannot make the launcher grow without bound.
  explicit LineSplitter(std::size_t max_line = 64 * 1024) : max_line_(max_line) {}
  /// Complete lines in `data` (without '\n'; a trailing '\r' is dropped too).
  std::vector<std::string> feed(const char* data, std::size_t size);
  /// The unfinished tail as a last line (at end of stream), or nothing.
  std::vector<std::string> finish();

 private:
  std::size_t max_line_;
  std::string partial_;
};

/// "[name]" padded to `width` characters of name, in an ANSI colour picked by `index` when `colour` is set.
std::string line_prefix(const std::string& name, std::size_t width, std::size_t index, bool colour);

}  // namespace msl::launcher
