#include "msl/launcher/output.hpp"

namespace msl::launcher {

std::vector<std::string> LineSplitter::feed(const char* data, std::size_t size) {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = data[i];
    if (c == '\n') {
      if (!partial_.empty() && partial_.back() == '\r') partial_.pop_back();
      lines.push_back(std::move(partial_));
      partial_.clear();
    } else {
      partial_ += c;
      if (partial_.size() >= max_line_) {
        lines.push_back(std::move(partial_));
        partial_.clear();
      }
    }
  }
  return lines;
}

std::vector<std::string> LineSplitter::finish() {
  std::vector<std::string> lines;
  if (!partial_.empty()) lines.push_back(std::move(partial_));
  partial_.clear();
  return lines;
}

std::string line_prefix(const std::string& name, std::size_t width, std::size_t index, bool colour) {
  // Six colours that read on dark and light terminals (no blue on black, no yellow on white).
  static constexpr const char* kColours[] = {"\033[36m", "\033[32m", "\033[35m",
                                             "\033[33m", "\033[34m", "\033[31m"};
  std::string text = "[" + name + "]";
  if (name.size() < width) text += std::string(width - name.size(), ' ');
  if (!colour) return text + " ";
  return std::string(kColours[index % 6]) + text + "\033[0m ";
}

}  // namespace msl::launcher
