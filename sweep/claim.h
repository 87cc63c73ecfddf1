#pragma once
// RunClaim — the right to run one item, taken atomically: OUT.claim created
// with O_CREAT | O_EXCL (atomic on local file systems and on NFSv3+ / Lustre),
// holding "host pid since runner" (runner 0 until the run starts). So two
// executors (two array tasks with one index, an MPI sweep and a stray --task)
// never write one run file.
// Released (removed) when the claim ends. A claim left by a killed process of
// this host is taken over once its pid and its run's pid (runner) are both
// gone: a run whose executor died gets SIGTERM and still writes its last
// frame, and must not meet a second writer. One from another host is
// reported, not broken.
#include <filesystem>
#include <optional>
#include <string>

namespace hopperflow::sweep {

class RunClaim {
 public:
  // The claim on `output`, or nullopt with `holder` = who holds it ("node7 pid 1234, since ...").
  static std::optional<RunClaim> take(const std::filesystem::path& output, std::string& holder);
  RunClaim(RunClaim&& o) noexcept : marker_(std::move(o.marker_)), since_(o.since_) { o.marker_.clear(); }
  RunClaim& operator=(RunClaim&&) = delete;
  ~RunClaim();
  // Records the pid of the process that runs the item (best effort: without it the claim names
  // the executor only).
  void set_runner(long long pid) const;
  // Removes the claim on a finished `output` that a killed executor left (killed after its run
  // ended, before it removed the claim), by the rule of a take-over; one that is held is kept.
  static void clear_stale(const std::filesystem::path& output);
  static std::filesystem::path marker_of(const std::filesystem::path& output) { return output.string() + ".claim"; }

 private:
  RunClaim(std::filesystem::path marker, long long since) : marker_(std::move(marker)), since_(since) {}
  std::filesystem::path marker_;
  long long since_ = 0;
};

}  // namespace hopperflow::sweep
