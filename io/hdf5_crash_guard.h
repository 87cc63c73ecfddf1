#pragma once
// libhdf5 1.10.8 can crash (SIGSEGV, SIGBUS, SIGFPE) on a damaged file before it
// reports an error. While a guard is alive on this thread, a crash inside
// libhdf5 (the faulting instruction, or the C library function it called, is
// libhdf5's) ends the process with exit status 1 and a message naming the
// file, instead of "Segmentation fault". Any other crash, the project's own
// code included, goes to the handler installed before (the default, or a
// sanitizer's).
//
//   const std::string message = Hdf5CrashGuard::message_for(path);  // once per file
//   { Hdf5CrashGuard guard(message); H5Fopen(...); ... }              // per read
#include <filesystem>
#include <string>

namespace hopperflow::io {

class Hdf5CrashGuard {
 public:
  // What a crash while reading `file` prints; made once, since a guard is made for every read.
  static std::string message_for(const std::filesystem::path& file);
  // `message` (from message_for) must outlive the guard.
  explicit Hdf5CrashGuard(const std::string& message);
  ~Hdf5CrashGuard();
  Hdf5CrashGuard(const Hdf5CrashGuard&) = delete;
  Hdf5CrashGuard& operator=(const Hdf5CrashGuard&) = delete;

 private:
  const std::string* previous_;  // the thread's guard message before this one
};

}  // namespace hopperflow::io
