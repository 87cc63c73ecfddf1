#include "io/hdf5_crash_guard.h"

#include <dlfcn.h>
#include <execinfo.h>
#include <fmt/core.h>
#include <link.h>
#include <signal.h>
#include <ucontext.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <mutex>

namespace hopperflow::io {
namespace {

// The message of this thread's outermost live guard (none: nullptr),
// formatted beforehand so that the handler only writes.
thread_local const std::string* t_message = nullptr;
struct sigaction g_previous_segv, g_previous_bus, g_previous_fpe;

// Executable address ranges of one library, found once at install.
struct Ranges {
  static constexpr int kMax = 16;
  struct Range {
    std::uintptr_t begin, end;
  } range[kMax];
  int count = 0;
  bool contains(std::uintptr_t address) const {
    for (int i = 0; i < count; ++i)
      if (address >= range[i].begin && address < range[i].end) return true;
    return false;
  }
};
Ranges g_hdf5, g_libc;

int collect_ranges(dl_phdr_info* info, std::size_t, void*) {
  const char* name = info->dlpi_name ? info->dlpi_name : "";
  const char* base = std::strrchr(name, '/') ? std::strrchr(name, '/') + 1 : name;
  Ranges* library = std::strncmp(base, "libhdf5", 7) == 0   ? &g_hdf5
                    : std::strncmp(base, "libc.so", 7) == 0 ? &g_libc
                                                            : nullptr;
  if (library == nullptr) return 0;
  for (int i = 0; i < info->dlpi_phnum && library->count < Ranges::kMax; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type == PT_LOAD && (ph.p_flags & PF_X))
      library->range[library->count++] = {info->dlpi_addr + ph.p_vaddr, info->dlpi_addr + ph.p_vaddr + ph.p_memsz};
  }
  return 0;
}

std::uintptr_t faulting_pc(void* context) {
  const auto* uc = static_cast<const ucontext_t*>(context);
#if defined(__x86_64__)
  return static_cast<std::uintptr_t>(uc->uc_mcontext.gregs[REG_RIP]);
#elif defined(__aarch64__)
  return static_cast<std::uintptr_t>(uc->uc_mcontext.pc);
#else
  (void)uc;
  return 0;
#endif
}

// A sanitizer's interposer of a C library function (memcpy, ...), which lives
// in the executable: named __interceptor_NAME (or exported as NAME at that address).
bool is_interposer(std::uintptr_t address) {
  Dl_info dl{};
  if (dladdr(reinterpret_cast<void*>(address), &dl) == 0 || dl.dli_sname == nullptr) return false;
  const char* s = dl.dli_sname;
  for (const char* prefix : {"__interceptor_", "___interceptor_", "__asan_", "__sanitizer_"})
    if (std::strncmp(s, prefix, std::strlen(prefix)) == 0) return true;
  for (const char* prefix : {"__interceptor_", "___interceptor_"}) {
    char name[256];
    const std::size_t p = std::strlen(prefix), n = std::strlen(s);
    if (p + n >= sizeof name) continue;
    std::memcpy(name, prefix, p);
    std::memcpy(name + p, s, n + 1);
    if (dl.dli_saddr != nullptr && dlsym(RTLD_DEFAULT, name) == dl.dli_saddr) return true;
  }
  return false;
}

// Whether the fault happened inside libhdf5: the faulting frame, or the first
// frame below C library functions (and their interposers) that it called, is
// in libhdf5. A fault in the project's own code is never blamed on the file.
bool fault_is_in_libhdf5(void* context) {
  const std::uintptr_t pc = faulting_pc(context);
  if (pc == 0 || g_hdf5.count == 0) return false;
  if (g_hdf5.contains(pc)) return true;
  void* frames[64];
  const int n = backtrace(frames, 64);
  int k = 0;
  while (k < n && reinterpret_cast<std::uintptr_t>(frames[k]) != pc) ++k;
  for (; k < n; ++k) {
    const auto address = reinterpret_cast<std::uintptr_t>(frames[k]);
    if (g_hdf5.contains(address)) return true;
    if (!g_libc.contains(address) && !is_interposer(address)) return false;
  }
  return false;
}

void on_crash(int sig, siginfo_t* info, void* context) {
  if (t_message != nullptr && fault_is_in_libhdf5(context)) {
    [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, t_message->data(), t_message->size());
    _exit(1);
  }
  // Not libhdf5's: hand the crash to whoever handled it before.
  const struct sigaction& prev = sig == SIGBUS ? g_previous_bus : sig == SIGFPE ? g_previous_fpe : g_previous_segv;
  if (prev.sa_flags & SA_SIGINFO) {
    prev.sa_sigaction(sig, info, context);
  } else if (prev.sa_handler != SIG_DFL && prev.sa_handler != SIG_IGN) {
    prev.sa_handler(sig);
  } else {
    signal(sig, SIG_DFL);  // the default action, as if no guard had been installed
    raise(sig);
  }
}

void install_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    dl_iterate_phdr(collect_ranges, nullptr);
    void* warm[1];
    backtrace(warm, 1);  // loads the unwinder now: the handler must not load libraries
    struct sigaction sa {};
    sa.sa_sigaction = on_crash;
    sa.sa_flags = SA_SIGINFO | SA_NODEFER;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGSEGV, &sa, &g_previous_segv);
    sigaction(SIGBUS, &sa, &g_previous_bus);
    sigaction(SIGFPE, &sa, &g_previous_fpe);
  });
}

}  // namespace

std::string Hdf5CrashGuard::message_for(const std::filesystem::path& file) {
  return fmt::format(
      "hopper: error: {}: damaged: the HDF5 library crashed reading it (a fault inside libhdf5, which some "
      "damaged files cause); the file is refused\n",
      file.string());
}

Hdf5CrashGuard::Hdf5CrashGuard(const std::string& message) : previous_(t_message) {
  install_once();
  if (t_message == nullptr) t_message = &message;  // a nested guard keeps the outermost message
}

Hdf5CrashGuard::~Hdf5CrashGuard() { t_message = previous_; }

}  // namespace hopperflow::io
