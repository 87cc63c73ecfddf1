#pragma once
// Small helpers shared by the renderer tests.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace hopperflow::testing {

// A per-process scratch directory under the system temp dir, e.g. /tmp/hopper_<tag>_<pid>.
inline std::filesystem::path temp_dir(const std::string& tag) {
  auto d = std::filesystem::temp_directory_path() / ("hopper_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace hopperflow::testing
