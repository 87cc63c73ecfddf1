// libFuzzer target: any bytes given as a run file are either read completely
// or refused with hopperflow::Error (never a crash, a hang or another exception).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "io/run_reader.h"

// A damaged object header can make HDF5 ask for terabytes: malloc then fails
// (as it does outside ASan) and HDF5 reports an error, which must reach us.
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }
// HDF5 1.10.8 leaks the metadata-cache entry it was loading when that load
// fails (allocated inside libhdf5 under H5C_protect; libhdf5 has no frame
// pointers, so the stack ends in the library): not the reader's memory.
extern "C" const char* __lsan_default_suppressions() { return "leak:libhdf5_serial.so\n"; }
// HDF5 1.10.8 decodes some damaged object headers past the end of its own
// buffers (an attribute message: HDFGroup/hdf5#5871, CVE-2025-2310; #1368):
// libhdf5's memory, seen only where it calls memcpy (the library is not
// instrumented); the reader's own memory stays checked.
extern "C" const char* __asan_default_suppressions() { return "interceptor_via_lib:libhdf5_serial.so\n"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/hopper-fuzz-" + std::to_string(getpid()) + ".h5";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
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
