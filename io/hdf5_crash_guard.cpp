#include "io/hdf5_crash_guard.h"

#include <fmt/core.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <mutex>

namespace hopperflow::io {
namespace {

// The guarded thread's message, formatted beforehand, so the handler only writes.
const char* g_message = nullptr;
std::size_t g_message_size = 0;
std::atomic<long> g_thread{0};  // the guarded thread's id (gettid), 0: none
thread_local int t_depth = 0;
struct sigaction g_previous_segv, g_previous_bus, g_previous_fpe;

long this_thread() { return static_cast<long>(syscall(SYS_gettid)); }

void on_crash(int sig, siginfo_t* info, void* context) {
  if (g_thread.load() == this_thread()) {
    [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, g_message, g_message_size);
    _exit(1);
  }
  // Not ours: hand the crash to whoever handled it before.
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

Hdf5CrashGuard::Hdf5CrashGuard(const std::string& message) : previous_depth_(t_depth) {
  install_once();
  if (t_depth++ == 0) {
    g_message = message.data();
    g_message_size = message.size();
    g_thread.store(this_thread());
  }
}

Hdf5CrashGuard::~Hdf5CrashGuard() {
  t_depth = previous_depth_;
  if (t_depth == 0) g_thread.store(0);
}

}  // namespace hopperflow::io
