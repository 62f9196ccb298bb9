// Minimal line logger to stderr, one prefix per node. Core libraries never log; nodes do.
#pragma once

#include <string>

namespace msl::runtime {

class Logger {
 public:
  explicit Logger(std::string name) : name_(std::move(name)) {}
  void info(const std::string& message) const;
  void warn(const std::string& message) const;
  void error(const std::string& message) const;

 private:
  void write(const char* level, const std::string& message) const;
  std::string name_;
};

}  // namespace msl::runtime
