#include "sweep/executor.h"

#include <fmt/core.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <list>
#include <optional>

#include "core/error.h"
#include "sweep/claim.h"
#include "sweep/process.h"
#include "sweep/run_state.h"

namespace hopperflow::sweep {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void ExecReport::add(const ExecReport& o) {
  done.insert(done.end(), o.done.begin(), o.done.end());
  failed.insert(failed.end(), o.failed.begin(), o.failed.end());
  held.insert(held.end(), o.held.begin(), o.held.end());
  interrupted = interrupted || o.interrupted;
}

std::vector<std::size_t> pending_items(const Plan& plan) {
  std::vector<std::size_t> todo;
  for (const auto& it : plan.items)
    if (!finished(inspect(plan, it).state)) todo.push_back(it.index);
  return todo;
}

std::vector<std::string> item_command(const Plan& plan, std::size_t i, bool quiet) {
  auto args = run_arguments(plan, plan.items.at(i));
  // Claimed and not finished for this plan: an interrupted .part of this run
  // is continued from its checkpoint (--continue); another scene's run, or
  // a .part that cannot be continued, is run again from the start.
  args.push_back("--force");
  if (quiet) args.push_back("--quiet");
  return args;
}

bool ItemRun::start(const Plan& plan, std::size_t i, const ExecOptions& opt, std::string& held) {
  const PlanItem& item = plan.items.at(i);
  auto claim = RunClaim::take(item.output, held);
  if (!claim) return false;
  // Claimed: look again (another process may have finished it meanwhile).
  if (finished(inspect(plan, item).state)) {
    held = "finished meanwhile";
    return false;
  }
  // The claim already makes this process the run's only writer; HDF5's own
  // file lock fails on file systems without flock (many NFS and Lustre
  // mounts). A value the user set is kept.
  setenv("HDF5_USE_FILE_LOCKING", "FALSE", 0);
  const auto args = item_command(plan, i, opt.quiet || opt.jobs > 1);
  if (opt.log) opt.log(fmt::format("{}", shell_command("hopper", args)));
  start_ = now_seconds();
  pid_ = start_process(opt.executable, args);
  claim->set_runner(pid_);
  index_ = i;
  claim_.emplace(std::move(*claim));
  return true;
}

bool ItemRun::poll(int& status) {
  if (pid_ <= 0 || !poll_process(pid_, status, &cpu_)) return false;
  wall_ = now_seconds() - start_;
  release();
  return true;
}

int ItemRun::wait() {
  const int status = wait_process(pid_, &cpu_);
  wall_ = now_seconds() - start_;
  release();
  return status;
}

void ItemRun::signal(int sig) const {
  if (pid_ > 0) kill(pid_, sig);
}

void ItemRun::release() {
  pid_ = -1;
  claim_.reset();
}

ItemRun::ItemRun(ItemRun&& o) noexcept
    : index_(o.index_), pid_(o.pid_), start_(o.start_), wall_(o.wall_), cpu_(o.cpu_), claim_(std::move(o.claim_)) {
  o.pid_ = -1;
  o.claim_.reset();
}
ItemRun::~ItemRun() {
  if (pid_ > 0) {  // an executor unwinding (an exception): end the run, keep its .part
    kill(pid_, SIGTERM);
    try {
      wait_process(pid_);
    } catch (const Error&) {
    }
  }
}

ExecReport run_local(const Plan& plan, const std::vector<std::size_t>& items, const ExecOptions& opt) {
  ExecReport report;
  std::list<ItemRun> running;
  std::size_t next = 0;
  bool forwarded = false;
  auto stopping = [&] { return opt.stop && opt.stop->load(); };
  auto log = [&](const std::string& line) {
    if (opt.log) opt.log(line);
  };
  while (next < items.size() || !running.empty()) {
    while (!stopping() && report.failed.empty() && next < items.size() && running.size() < std::max(1u, opt.jobs)) {
      std::string held;
      const std::size_t i = items[next++];
      running.emplace_back();
      if (!running.back().start(plan, i, opt, held)) running.pop_back();
      if (!held.empty() && held != "finished meanwhile") {
        log(fmt::format("run for {} skipped: {}", plan.items[i].label(), held));
        report.held.emplace_back(i, held);
      }
    }
    if (stopping() && !forwarded) {
      // A Ctrl-C reaches the children anyway, a `kill` of this process does not.
      const int sig = opt.stop_signal ? opt.stop_signal() : SIGTERM;
      for (const auto& r : running) r.signal(sig ? sig : SIGTERM);
      forwarded = report.interrupted = true;
    }
    if (running.empty()) break;
    bool any = false;
    for (auto it = running.begin(); it != running.end();) {
      int rc = 0;
      if (!it->poll(rc)) {
        ++it;
        continue;
      }
      any = true;
      const std::size_t i = it->index();
      const std::string label = plan.items[i].label();
      if (rc == 0) {
        report.done.push_back(i);
        log(fmt::format("run for {} done ({:.1f} s, {:.1f} s CPU)", label, it->wall_seconds(), it->cpu_seconds()));
      } else if (rc == kInterruptedStatus || rc == 128 + SIGINT || rc == 128 + SIGTERM) {
        report.interrupted = true;
        log(fmt::format("run for {} stopped (its .part is kept)", label));
      } else {
        report.failed.emplace_back(i, rc);
        log(fmt::format("run for {} failed (exit status {}){}", label, rc,
                        running.size() > 1 ? "; waiting for the runs still going" : ""));
      }
      it = running.erase(it);
    }
    if (!any) usleep(20000);  // 50 polls a second: nothing next to a run's minutes
  }
  return report;
}

}  // namespace hopperflow::sweep
