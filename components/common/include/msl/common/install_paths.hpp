// Where an executable finds the shipped configuration: installed (<prefix>/bin/x -> <prefix>/share/msl/config)
// or, in a build tree, the source tree's config folder it was built from. DDS-free, header-only.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

namespace msl::install {

/// The folder of the running executable ("." if unknown).
inline std::string executable_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

/// <prefix>/share/msl/config beside an installed executable, else `source_config_dir` (a build tree).
inline std::string config_dir(const std::string& source_config_dir) {
  std::error_code ec;
  const std::filesystem::path installed =
      (std::filesystem::path(executable_dir()) / "../share/msl/config").lexically_normal();
  return std::filesystem::is_directory(installed, ec) ? installed.string() : source_config_dir;
}

}  // namespace msl::install
