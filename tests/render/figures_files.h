#pragma once
// Output directories and file reading shared by the figure tests.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace hopperflow::figtest {

// An empty directory <tmp>/hopper_<name>_<pid> (the pid keeps test processes
// running at the same time apart); HOPPER_FIGURES_KEEP=DIR puts it under DIR
// as DIR/<name> instead and keeps it, for looking at the output.
inline std::filesystem::path fresh_dir(const std::string& name) {
  namespace fs = std::filesystem;
  const char* keep = std::getenv("HOPPER_FIGURES_KEEP");
  fs::path dir = keep ? fs::path(keep) / name
                      : fs::temp_directory_path() / ("hopper_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace hopperflow::figtest
