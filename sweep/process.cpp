#include "sweep/process.h"

#include <fmt/core.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.h"

namespace hopperflow::sweep {

pid_t start_process(const std::string& executable, const std::vector<std::string>& args) {
  std::vector<std::string> all{executable};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw Error(fmt::format("cannot start {}: {}", executable, std::strerror(errno)));
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(128 + SIGTERM);  // the parent died before prctl took effect
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    execv(executable.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int exit_status(int status) {
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

namespace {
double cpu_of(const struct rusage& u) {
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
}  // namespace

int wait_process(pid_t pid, double* cpu_seconds) {
  int status = 0;
  struct rusage usage {};
  while (wait4(pid, &status, 0, &usage) < 0) {
    if (errno != EINTR) throw Error(fmt::format("waiting for process {} failed: {}", pid, std::strerror(errno)));
  }
  if (cpu_seconds) *cpu_seconds = cpu_of(usage);
  return exit_status(status);
}

bool poll_process(pid_t pid, int& status, double* cpu_seconds) {
  int raw = 0;
  struct rusage usage {};
  const pid_t r = wait4(pid, &raw, WNOHANG, &usage);
  if (r == 0) return false;
  if (r < 0) {
    if (errno == EINTR) return false;
    throw Error(fmt::format("waiting for process {} failed: {}", pid, std::strerror(errno)));
  }
  status = exit_status(raw);
  if (cpu_seconds) *cpu_seconds = cpu_of(usage);
  return true;
}

std::string self_executable() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("/proc/self/exe") : p.string();
}

}  // namespace hopperflow::sweep
