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

// O_EXCL: fails with EEXIST if the marker is there, whoever made it.
bool create_marker(const fs::path& marker) {
  const int fd = open(marker.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) {
    if (errno == EEXIST) return false;
    throw Error(fmt::format("{}: cannot claim the run: {}", marker.string(), std::strerror(errno)));
  }
  const std::string text = fmt::format("{} {} {}\n", host_name(), getpid(), static_cast<long long>(std::time(nullptr)));
  const bool ok = write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  close(fd);
  if (!ok) {
    unlink(marker.c_str());
    throw Error(fmt::format("{}: cannot write the claim", marker.string()));
  }
  return true;
}

}  // namespace

std::optional<RunClaim> RunClaim::take(const fs::path& output, std::string& holder) {
  const fs::path marker = marker_of(output);
  std::error_code ec;
  fs::create_directories(marker.parent_path(), ec);
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (create_marker(marker)) return RunClaim(marker);
    std::ifstream in(marker);
    std::string host;
    long long pid = 0, since = 0;
    in >> host >> pid >> since;
    if (!in) {
      holder = fmt::format("unreadable claim {}", marker.string());
      return std::nullopt;
    }
    const bool here = host == host_name();
    if (here && pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      // Its process is gone (killed): the claim is stale. The take-over is
      // itself claimed (O_EXCL on OUT.claim.takeover), so of two processes
      // that find it stale only one removes it; the other then finds the new
      // marker.
      const fs::path takeover = marker.string() + ".takeover";
      if (!create_marker(takeover)) continue;
      std::ifstream again(marker);
      std::string host2;
      long long pid2 = 0;
      again >> host2 >> pid2;
      if (host2 == host && pid2 == pid) unlink(marker.c_str());
      const bool mine = create_marker(marker);
      unlink(takeover.c_str());
      if (mine) return RunClaim(marker);
      continue;
    }
    char when[32] = "?";
    const std::time_t t = static_cast<std::time_t>(since);
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
    holder = fmt::format("claimed by {} pid {} since {} ({}{})", host, pid, when, marker.string(),
                         here ? "" : "; if no such process runs any more, remove the file");
    return std::nullopt;
  }
  holder = fmt::format("claim {} is contended", marker.string());
  return std::nullopt;
}

RunClaim::~RunClaim() {
  if (!marker_.empty()) unlink(marker_.c_str());
}

}  // namespace hopperflow::sweep
