#include "msl/common/log.hpp"

#include <cstdio>

namespace msl::runtime {

void Logger::write(const char* level, const std::string& message) const {
  // One fprintf per line keeps lines whole when several threads log.
  std::fprintf(stderr, "[%s] [%s] %s\n", level, name_.c_str(), message.c_str());
}
void Logger::info(const std::string& message) const { write("INFO", message); }
void Logger::warn(const std::string& message) const { write("WARN", message); }
void Logger::error(const std::string& message) const { write("ERROR", message); }

}  // namespace msl::runtime
