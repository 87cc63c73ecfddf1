#pragma once
// Child processes of a sweep: each run is its own `hopper run` process, so a
// run's failure, memory or crash stays its own.
#include <sys/types.h>

#include <string>
#include <vector>

namespace hopperflow::sweep {

// Starts `executable args...` and returns its pid. The child gets SIGTERM if
// the starting process dies (a killed executor or MPI rank does not leave
// orphaned runs that keep writing: each stops and leaves its .part).
pid_t start_process(const std::string& executable, const std::vector<std::string>& args);

// Waits for `pid` (retrying on EINTR); returns its exit status, 128+n if
// killed by signal n. `cpu_seconds` (if given) gets its user + system time.
int wait_process(pid_t pid, double* cpu_seconds = nullptr);
// As wait_process, without blocking: false if it is still running.
bool poll_process(pid_t pid, int& status, double* cpu_seconds = nullptr);
// A waitpid status as an exit status (128+n if killed by signal n).
int exit_status(int wait_status);

// The path of the running executable (/proc/self/exe resolved).
std::string self_executable();

}  // namespace hopperflow::sweep
