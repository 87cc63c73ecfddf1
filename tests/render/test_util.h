#pragma once
// Small functions shared by the renderer tests.
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <vector>
#include <string>

namespace hopperflow::testing {

// A per-process scratch directory under the system temp dir, e.g.
// /tmp/hopper_<tag>_<pid>, removed when the test program exits.
inline std::filesystem::path temp_dir(const std::string& tag) {
  struct Remover {
    std::filesystem::path dir;
    ~Remover() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  };
  auto d = std::filesystem::temp_directory_path() / ("hopper_" + tag + "_" + std::to_string(::getpid()));
  static thread_local std::vector<std::unique_ptr<Remover>> removers;
  if (!std::filesystem::exists(d)) removers.push_back(std::make_unique<Remover>(Remover{d}));
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace hopperflow::testing
