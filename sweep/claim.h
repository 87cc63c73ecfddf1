#pragma once
// RunClaim — the right to run one item, taken atomically: OUT.claim created
// with O_CREAT | O_EXCL (atomic on local file systems and on NFSv3+ / Lustre),
// holding "host pid". So two executors (two array tasks with one index, an
// MPI sweep and a stray --task) never write one run file. Released (removed)
// when the claim ends. A claim left by a killed process of this host (its pid
// gone) is taken over; one from another host is reported, not broken.
#include <filesystem>
#include <optional>
#include <string>

namespace hopperflow::sweep {

class RunClaim {
 public:
  // The claim on `output`, or nullopt with `holder` = who holds it ("node7 pid 1234, since ...").
  static std::optional<RunClaim> take(const std::filesystem::path& output, std::string& holder);
  RunClaim(RunClaim&& o) noexcept : marker_(std::move(o.marker_)) { o.marker_.clear(); }
  RunClaim& operator=(RunClaim&&) = delete;
  ~RunClaim();
  static std::filesystem::path marker_of(const std::filesystem::path& output) { return output.string() + ".claim"; }

 private:
  explicit RunClaim(std::filesystem::path marker) : marker_(std::move(marker)) {}
  std::filesystem::path marker_;
};

}  // namespace hopperflow::sweep
