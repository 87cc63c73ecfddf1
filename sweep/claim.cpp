#include "sweep/claim.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>

#include "core/error.h"

namespace hopperflow::sweep {
namespace fs = std::filesystem;

namespace {

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown-host";
  return buf;
}

// A claim's text: "host pid since runner" (runner 0: not recorded yet).
std::string marker_text(long long since, long long runner) {
  return fmt::format("{} {} {} {}\n", host_name(), getpid(), since, runner);
}

// O_EXCL: fails with EEXIST if the marker is there, whoever made it. `since` gets the claim's time.
bool create_marker(const fs::path& marker, long long& since) {
  const int fd = open(marker.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) {
    if (errno == EEXIST) return false;
    throw Error(fmt::format("{}: cannot claim the run: {}", marker.string(), std::strerror(errno)));
  }
  since = static_cast<long long>(std::time(nullptr));
  const std::string text = marker_text(since, 0);
  const bool ok = write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  close(fd);
  if (!ok) {
    unlink(marker.c_str());
    throw Error(fmt::format("{}: cannot write the claim", marker.string()));
  }
  return true;
}

// A process of this host that has ended: no such pid, or a zombie (an
// orphaned run's parent may be an init that never reaps it).
bool gone(long long pid) {
  if (pid <= 0) return true;
  if (kill(static_cast<pid_t>(pid), 0) != 0) return errno == ESRCH;
  std::ifstream stat(fmt::format("/proc/{}/stat", pid));
  std::string line;
  std::getline(stat, line);
  const auto paren = line.rfind(')');  // "pid (comm) state ...": comm may hold spaces and parentheses
  return paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] == 'Z';
}

}  // namespace

std::optional<RunClaim> RunClaim::take(const fs::path& output, std::string& holder) {
  const fs::path marker = marker_of(output);
  std::error_code ec;
  fs::create_directories(marker.parent_path(), ec);
  long long mine_since = 0;
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (create_marker(marker, mine_since)) return RunClaim(marker, mine_since);
    std::ifstream in(marker);
    std::string host;
    long long pid = 0, since = 0, runner = 0;
    in >> host >> pid >> since;
    if (!in) {
      holder = fmt::format("unreadable claim {}", marker.string());
      return std::nullopt;
    }
    if (!(in >> runner)) runner = 0;  // not recorded (yet)
    const bool here = host == host_name();
    const bool executor_gone = here && pid > 0 && gone(pid);
    if (executor_gone && gone(runner)) {
      // Its process is gone (killed): the claim is stale. The take-over is
      // itself claimed (O_EXCL on OUT.claim.takeover), so of two processes
      // that find it stale only one removes it; the other then finds the new
      // marker.
      const fs::path takeover = marker.string() + ".takeover";
      long long unused = 0;
      if (!create_marker(takeover, unused)) continue;
      std::ifstream again(marker);
      std::string host2;
      long long pid2 = 0;
      again >> host2 >> pid2;
      if (host2 == host && pid2 == pid) unlink(marker.c_str());
      const bool mine = create_marker(marker, mine_since);
      unlink(takeover.c_str());
      if (mine) return RunClaim(marker, mine_since);
      continue;
    }
    char when[32] = "?";
    const std::time_t t = static_cast<std::time_t>(since);
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
    holder = fmt::format("claimed by {} pid {} since {} ({}{})", host, pid, when, marker.string(),
                         executor_gone ? fmt::format("; that process has ended, its run pid {} is still stopping", runner)
                         : here        ? ""
                                       : "; if no such process runs any more, remove the file");
    return std::nullopt;
  }
  holder = fmt::format("claim {} is contended", marker.string());
  return std::nullopt;
}

void RunClaim::clear_stale(const fs::path& output) {
  std::error_code ec;
  if (!fs::exists(marker_of(output), ec)) return;
  std::string holder;
  take(output, holder);  // taken over, then released as the temporary ends
}

void RunClaim::set_runner(long long pid) const {
  // Replaced whole (rename), so a reader sees the old text or the new, never a part.
  const fs::path tmp = marker_.string() + ".new";
  {
    std::ofstream out(tmp);
    out << marker_text(since_, pid);
    if (!out.flush()) return;
  }
  if (rename(tmp.c_str(), marker_.c_str()) != 0) unlink(tmp.c_str());
}

RunClaim::~RunClaim() {
  if (!marker_.empty()) unlink(marker_.c_str());
}

}  // namespace hopperflow::sweep
