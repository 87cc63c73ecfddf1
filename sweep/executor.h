#pragma once
// Executors run the items of a plan, each as its own `hopper run` process:
// run_local up to K at once on this host (run_mpi in sweep/mpi_executor.h
// hands items out across MPI ranks). Items whose run file is complete are
// never run; an item is claimed (RunClaim) before it starts.
#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sweep/claim.h"
#include "sweep/plan.h"

namespace hopperflow::sweep {

struct ExecOptions {
  std::string executable;   // the hopper binary the runs use
  unsigned jobs = 1;        // runs at once (run_local)
  bool quiet = false;       // --quiet to each run (always with jobs > 1: progress lines would interleave)
  const std::atomic<bool>* stop = nullptr;  // set by SIGINT/SIGTERM: start no more, pass the signal on
  std::function<int()> stop_signal;         // which signal set it
  std::function<void(const std::string&)> log;  // progress lines (stderr)
};

struct ExecReport {
  std::vector<std::size_t> done;                                   // ran to completion now
  std::vector<std::pair<std::size_t, int>> failed;                 // item, exit status
  std::vector<std::pair<std::size_t, std::string>> held;           // claimed by another process
  bool interrupted = false;                                        // stopped by a signal
  void add(const ExecReport& other);
};

// The items of the plan whose run is not finished (missing, partial, foreign), in plan order.
std::vector<std::size_t> pending_items(const Plan& plan);

// The `hopper` arguments that run item `i` (run_arguments, plus --quiet).
std::vector<std::string> item_command(const Plan& plan, std::size_t i, bool quiet);

// Runs the items, up to opt.jobs at once, and waits for all of them.
ExecReport run_local(const Plan& plan, const std::vector<std::size_t>& items, const ExecOptions& opt);

// One item being run: its claim and process. Shared by the executors.
class ItemRun {
 public:
  // Claims item i and starts its process; false (and `held` says by whom) if claimed elsewhere.
  bool start(const Plan& plan, std::size_t i, const ExecOptions& opt, std::string& held);
  bool running() const { return pid_ > 0; }
  bool poll(int& status);   // true once finished (claim released)
  int wait();               // blocks; the exit status (claim released)
  // Of the finished run: wall time since start, and its process's CPU time [s].
  double wall_seconds() const { return wall_; }
  double cpu_seconds() const { return cpu_; }
  void signal(int sig) const;
  std::size_t index() const { return index_; }
  ItemRun() = default;
  ItemRun(ItemRun&&) noexcept;
  ItemRun& operator=(ItemRun&&) = delete;
  ~ItemRun();

 private:
  std::size_t index_ = 0;
  int pid_ = -1;
  double start_ = 0, wall_ = 0, cpu_ = 0;
  std::optional<RunClaim> claim_;
  void release();
};

double now_seconds();  // a steady clock [s]

// Exit status of a `hopper run` stopped by SIGINT or SIGTERM (its .part kept).
constexpr int kInterruptedStatus = 130;

}  // namespace hopperflow::sweep
