// libFuzzer target: any bytes given as a run file are either read completely
// or refused with hopperflow::Error (never a crash, a hang or another exception).
// The one other ending: a fault inside libhdf5 that the reader's crash guard
// contains (exit status 1 and its message), as in `hopper`; the input is then
// left in $HOPPER_FUZZ_WORKDIR (default /tmp) for fuzz/run_in_forks.sh to judge.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "core/error.h"
#include "io/run_reader.h"

// A damaged object header can make HDF5 ask malloc for gigabytes or terabytes:
// malloc then fails, below libFuzzer's malloc limit (2048 MB), as it may outside
// ASan, and HDF5 reports an error, which must reach us. The project's own
// `new` still reports such a request (ASan's operator new does not return null).
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1:max_allocation_size_mb=2000"; }
// Undefined behaviour stops the run with a report, as the address errors do.
extern "C" const char* __ubsan_default_options() { return "halt_on_error=1:print_stacktrace=1"; }
// HDF5 1.10.8 leaks the metadata-cache entry it was loading when that load
// fails (allocated inside libhdf5 under H5C_protect; libhdf5 has no frame
// pointers, so the stack ends in the library): not the reader's memory.
extern "C" const char* __lsan_default_suppressions() { return "leak:libhdf5_serial.so\n"; }
// HDF5 1.10.8 decodes some damaged object headers past the end of its own
// buffers (an attribute message: HDFGroup/hdf5#5871, CVE-2025-2310; #1368):
// libhdf5's memory, seen only where it calls memcpy (the library is not
// instrumented); the reader's own memory stays checked.
extern "C" const char* __asan_default_suppressions() { return "interceptor_via_lib:libhdf5_serial.so\n"; }

namespace {
char g_input[4096];  // plain storage: still valid in the atexit handler
void remove_input() { std::remove(g_input); }
const char* input_path() {
  const char* dir = std::getenv("HOPPER_FUZZ_WORKDIR");
  std::snprintf(g_input, sizeof g_input, "%s/input-XXXXXX.h5", dir && *dir ? dir : "/tmp");
  const int fd = mkstemps(g_input, 3);  // a name no other process uses
  if (fd < 0) std::abort();
  close(fd);
  std::atexit(remove_input);  // an input is left behind only by a crash
  return g_input;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const path = input_path();
  if (FILE* f = std::fopen(path, "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  try {
    hopperflow::io::RunReader r(path);
    for (std::int64_t k = 0; k < r.frame_count() && k < 64; ++k) r.read_frame(k);
    r.read_series("exits");
    r.read_system_stress();
  } catch (const hopperflow::Error&) {
  }
  return 0;
}
