#pragma once
// libhdf5 1.10.8 can crash (SIGSEGV, SIGBUS, SIGFPE) on a damaged file before it
// reports an error. While a guard is alive on this thread, such a crash ends
// the process with exit status 1 and a message naming the file, instead of
// "Segmentation fault"; any other crash goes to the handler installed before
// (the default, or a sanitizer's).
//
//   { Hdf5CrashGuard guard(path); H5Fopen(...); ... }
#include <filesystem>

namespace hopperflow::io {

class Hdf5CrashGuard {
 public:
  explicit Hdf5CrashGuard(const std::filesystem::path& file);
  ~Hdf5CrashGuard();
  Hdf5CrashGuard(const Hdf5CrashGuard&) = delete;
  Hdf5CrashGuard& operator=(const Hdf5CrashGuard&) = delete;

 private:
  int previous_depth_;
};

}  // namespace hopperflow::io
