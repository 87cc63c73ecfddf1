// run_mpi with MPI: rank 0 is the dispenser and a worker; the other ranks ask it for items.
#include "sweep/mpi_executor.h"

#include <fmt/core.h>
#include <mpi.h>
#include <signal.h>
#include <unistd.h>


#include "core/error.h"

namespace hopperflow::sweep {

namespace {

constexpr int kTagRequest = 1, kTagAssign = 2;
// A request from a rank: what became of its last item, and whether it stops.
enum Outcome : long long { kNone = 0, kRan = 1, kHeld = 2 };
struct Request {
  long long item = -1, outcome = kNone, status = 0, stopping = 0;
  double wall_seconds = 0, cpu_seconds = 0;  // of the item's run
};

double now() { return now_seconds(); }

// Records an item's end in the report (on rank 0) and says so.
void record(ExecReport& report, const Plan& plan, std::size_t i, int rc, int rank, double wall, double cpu,
            const ExecOptions& opt) {
  const std::string label = plan.items[i].label();
  std::string line;
  if (rc == 0) {
    report.done.push_back(i);
    line = fmt::format("run for {} done (rank {}, {:.1f} s, {:.1f} s CPU)", label, rank, wall, cpu);
  } else if (rc == kInterruptedStatus || rc == 128 + SIGINT || rc == 128 + SIGTERM) {
    report.interrupted = true;
    line = fmt::format("run for {} stopped on rank {} (its .part is kept)", label, rank);
  } else {
    report.failed.emplace_back(i, rc);
    line = fmt::format("run for {} failed on rank {} (exit status {})", label, rank, rc);
  }
  if (opt.log) opt.log(line);
}

// Runs item i to its end on this rank, passing a stop signal on; returns its exit status.
int run_item(ItemRun& run, const ExecOptions& opt) {
  bool forwarded = false;
  for (;;) {
    int rc = 0;
    if (run.poll(rc)) return rc;
    if (opt.stop && opt.stop->load() && !forwarded) {
      const int sig = opt.stop_signal ? opt.stop_signal() : SIGTERM;
      run.signal(sig ? sig : SIGTERM);
      forwarded = true;
    }
    usleep(20000);
  }
}

}  // namespace

bool mpi_built() { return true; }

MpiResult run_mpi(const Plan& plan, const std::vector<std::size_t>& items, const ExecOptions& opt_in) {
  if (MPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw Error("MPI_Init failed");
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ExecOptions opt = opt_in;
  opt.quiet = true;  // progress lines of many ranks would interleave
  if (opt_in.log) opt.log = [rank, log = opt_in.log](const std::string& l) { log(fmt::format("[rank {}] {}", rank, l)); };
  MpiResult res;
  res.is_root = rank == 0;
  res.ranks = size;
  const double t0 = now();
  auto stopping = [&] { return opt.stop && opt.stop->load(); };

  if (rank == 0) {
    std::size_t next = 0;
    int workers = size - 1;  // ranks still asking
    double busy = 0;
    ItemRun own;
    bool forwarded = false;
    for (;;) {
      while (!own.running() && !stopping() && next < items.size()) {
        std::string held;
        const std::size_t i = items[next++];
        if (!own.start(plan, i, opt, held) && held != "finished meanwhile") {
          res.report.held.emplace_back(i, held);
          opt.log(fmt::format("run for {} skipped: {}", plan.items[i].label(), held));
        }
      }
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        Request q;
        MPI_Recv(&q, sizeof q, MPI_BYTE, st.MPI_SOURCE, kTagRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        busy += q.wall_seconds;
        res.cpu_seconds += q.cpu_seconds;
        if (q.outcome == kRan)
          record(res.report, plan, static_cast<std::size_t>(q.item), static_cast<int>(q.status), st.MPI_SOURCE,
                 q.wall_seconds, q.cpu_seconds, opt);
        if (q.outcome == kHeld) res.report.held.emplace_back(static_cast<std::size_t>(q.item), "claimed by another process");
        if (q.stopping) res.report.interrupted = true;
        long long assign = -1;
        if (!q.stopping && !stopping() && next < items.size()) assign = static_cast<long long>(items[next++]);
        if (assign < 0) --workers;
        MPI_Send(&assign, 1, MPI_LONG_LONG, st.MPI_SOURCE, kTagAssign, MPI_COMM_WORLD);
        continue;
      }
      if (own.running()) {
        int rc = 0;
        const std::size_t i = own.index();
        if (own.poll(rc)) {
          busy += own.wall_seconds();
          res.cpu_seconds += own.cpu_seconds();
          record(res.report, plan, i, rc, 0, own.wall_seconds(), own.cpu_seconds(), opt);
          continue;
        }
        if (stopping() && !forwarded) {
          const int sig = opt.stop_signal ? opt.stop_signal() : SIGTERM;
          own.signal(sig ? sig : SIGTERM);
          forwarded = true;
        }
      }
      if (!own.running() && (next >= items.size() || stopping()) && workers == 0) break;
      usleep(10000);
    }
    if (stopping()) res.report.interrupted = true;
    const double wall = now() - t0;
    res.busy_fraction = wall > 0 ? busy / (size * wall) : 1.0;
  } else {
    Request q;
    for (;;) {
      q.stopping = stopping() ? 1 : 0;
      MPI_Send(&q, sizeof q, MPI_BYTE, 0, kTagRequest, MPI_COMM_WORLD);
      long long assign = -1;
      MPI_Recv(&assign, 1, MPI_LONG_LONG, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (assign < 0) break;
      const auto i = static_cast<std::size_t>(assign);
      q = Request{};
      q.item = assign;
      ItemRun run;
      std::string held;
      if (run.start(plan, i, opt, held)) {
        q.outcome = kRan;
        q.status = run_item(run, opt);
        q.wall_seconds = run.wall_seconds();
        q.cpu_seconds = run.cpu_seconds();
      } else {
        q.outcome = held == "finished meanwhile" ? kNone : kHeld;
        if (q.outcome == kHeld) opt.log(fmt::format("run for {} skipped: {}", plan.items[i].label(), held));
      }
    }
  }
  MPI_Finalize();
  return res;
}

}  // namespace hopperflow::sweep
