// `hopper reproduce [--openings 4,5,6,7,8] [--seeds 1] [--duration T] -o DIR`:
// the paper's sweep of openings as a plan of runs (sweep/), executed and merged.
//   (default)          plan, run every unfinished run here (--jobs K at once,
//                      or across the ranks under mpirun/srun), then merge
//   --plan             write DIR/plan.json only
//   --print-commands   one self-contained `hopper run ...` line per run of DIR/plan.json
//   --task I           run item I of DIR/plan.json (a job-array task)
//   --merge            analyse the finished runs of DIR/plan.json: tables, figures, report
//   --movies           after the merge, `hopper render` of each finished run and of all side by side
//   --json             the summary (plan, every run's state, the merge) as one JSON object on stdout
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/commands.h"
#include "app/stop_signals.h"
#include "core/error.h"
#include "sweep/claim.h"
#include "sweep/executor.h"
#include "sweep/merge.h"
#include "sweep/mpi_executor.h"
#include "sweep/plan.h"
#include "sweep/process.h"
#include "sweep/run_state.h"

namespace hopperflow::app {
namespace {
namespace fs = std::filesystem;

struct ReproduceOptions {
  sweep::SweepSpec spec;
  std::string scene;  // empty: the installed paper scene (default_scene)
  bool quiet = false;
  bool movies = false;  // a movie per run and the comparison movie of the sweep
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());  // runs at once
  bool plan_only = false, print_commands = false, merge_only = false;
  bool json = false;
  std::optional<std::size_t> task;
};

// While alive, what goes to stdout (this process's text and the summaries of
// its `hopper run`/`analyze`/`figures` children, which inherit the descriptor)
// goes to stderr, so that --json leaves stdout to the one JSON object.
class StdoutToStderr {
 public:
  StdoutToStderr() {
    std::fflush(stdout);
    saved_ = ::dup(STDOUT_FILENO);
    if (saved_ < 0 || ::dup2(STDERR_FILENO, STDOUT_FILENO) < 0)
      throw Error("--json: cannot redirect stdout while the sweep runs");
  }
  ~StdoutToStderr() {
    std::fflush(stdout);
    ::dup2(saved_, STDOUT_FILENO);
    ::close(saved_);
  }
  StdoutToStderr(const StdoutToStderr&) = delete;
  StdoutToStderr& operator=(const StdoutToStderr&) = delete;

 private:
  int saved_ = -1;
};

// One plan item for --json: what it is, where it goes and where it stands.
nlohmann::json item_json(const sweep::Plan& plan, const sweep::PlanItem& it, const sweep::ItemStatus& st,
                         bool with_command, const std::string& executable) {
  nlohmann::json j;
  j["index"] = it.index;
  j["opening"] = it.opening;
  j["seed"] = it.seed;
  j["output"] = it.output.string();
  j["state"] = sweep::state_name(st.state);
  j["detail"] = st.detail;
  j["commit"] = st.creator.commit;  // of a finished run, else ""
  j["dirty"] = st.creator.dirty;
  if (with_command) j["command"] = sweep::shell_command(executable, sweep::run_arguments(plan, it));
  return j;
}

// The sweep for --json: the plan and every item's state (`statuses` by plan index, or read from the files).
nlohmann::json sweep_json(const sweep::Plan& plan, const std::vector<sweep::ItemStatus>& statuses, bool with_commands,
                          const std::string& executable) {
  nlohmann::json j;
  j["output"] = plan.dir.string();
  j["plan"] = plan.file().string();
  j["scene"] = plan.scene.string();
  j["runs"] = nlohmann::json::array();
  std::size_t finished = 0;
  for (const auto& it : plan.items) {
    const sweep::ItemStatus st = it.index < statuses.size() ? statuses[it.index] : sweep::inspect(plan, it);
    finished += sweep::finished(st.state);
    j["runs"].push_back(item_json(plan, it, st, with_commands, executable));
  }
  j["finished"] = finished;
  return j;
}

// The paper scene shipped with this hopper, looked up from the executable, not
// the working directory: installed (<prefix>/bin/hopper ->
// <prefix>/share/hopperflow/scenes), next to the binary, or in the source tree
// it was built from.
fs::path default_scene() {
  const fs::path exe_dir = fs::path(sweep::self_executable()).parent_path();
  const fs::path candidates[] = {exe_dir / ".." / "share" / "hopperflow" / "scenes" / "paper.toml",
                                 exe_dir / "scenes" / "paper.toml", fs::path(HOPPER_SOURCE_SCENES) / "paper.toml"};
  for (const auto& p : candidates)
    if (fs::exists(p)) return fs::weakly_canonical(p);
  throw Error(fmt::format("no default scene: none of {}, {}, {} exists; name one with --scene",
                          candidates[0].string(), candidates[1].string(), candidates[2].string()));
}

sweep::ExecOptions exec_options(const ReproduceOptions& opt) {
  sweep::ExecOptions e;
  e.executable = sweep::self_executable();
  e.jobs = opt.jobs;
  e.quiet = opt.quiet;
  e.stop = &StopSignals::flag();
  e.stop_signal = [] { return StopSignals::signal(); };
  e.log = [](const std::string& line) { fmt::print(stderr, "hopper reproduce: {}\n", line); };
  return e;
}

// Throws for what an execution did not finish: ExitCode 130 after a signal,
// an Error naming the failed (or elsewhere-claimed) runs otherwise.
void check(const sweep::Plan& plan, const sweep::ExecReport& r) {
  if (r.interrupted) throw ExitCode{130};
  std::string why;
  for (const auto& [i, rc] : r.failed) why += fmt::format("\n  {} (item {}): exit status {}", plan.items[i].label(), i, rc);
  for (const auto& [i, who] : r.held) why += fmt::format("\n  {} (item {}): {}", plan.items[i].label(), i, who);
  if (!why.empty())
    throw Error(fmt::format("{} of the sweep's runs did not run to the end:{}",
                            r.failed.size() + r.held.size(), why));
}

// movies/<run>.mp4 of every finished run and movies/sweep.mp4 side by side; the worst exit status.
int render_movies(const sweep::Plan& plan, const sweep::ExecOptions& e) {
  const fs::path movies = plan.dir / "movies";
  fs::create_directories(movies);
  std::vector<std::string> files;
  for (const auto& it : plan.items)
    if (sweep::finished(sweep::inspect(plan, it).state)) files.push_back(it.output.string());
  auto self = [&](const std::vector<std::string>& args) {
    e.log(sweep::shell_command("hopper", args));
    const int rc = sweep::wait_process(sweep::start_process(e.executable, args));
    if (rc == 130) throw ExitCode{130};
    return rc;
  };
  int rc = 0;
  for (const auto& f : files)
    rc = std::max(rc, self({"render", f, "-o", (movies / fs::path(f).stem()).string() + ".mp4", "-q", "--force"}));
  if (files.empty()) return rc;
  std::vector<std::string> compare{"render"};
  compare.insert(compare.end(), files.begin(), files.end());
  compare.insert(compare.end(), {"-o", (movies / "sweep.mp4").string(), "-q", "--force"});
  return std::max(rc, self(compare));
}

// `json` (if given) gets the summary before anything is thrown, so a failed merge still reports it.
void merge(const sweep::Plan& plan, const sweep::ExecOptions& e, bool require_all, bool movies, nlohmann::json* json) {
  const sweep::MergeReport m = sweep::merge(plan, e);
  fmt::print("{}", sweep::report_text(plan, m));
  fmt::print("report written to {}\n", (plan.dir / "report.md").string());
  if (json) {
    *json = sweep_json(plan, m.items, false, e.executable);
    (*json)["report"] = (plan.dir / "report.md").string();
    (*json)["tables"] = plan.tables_dir().string();
    (*json)["analyze_status"] = m.analyze_status;
    (*json)["figures"] = plan.figures_dir().string();
    (*json)["figures_status"] = m.figures_status;
  }
  if (m.analyze_status == 130 || m.figures_status == 130) throw ExitCode{130};
  if (m.finished == 0) throw Error(fmt::format("{}: no run of the plan is finished yet: nothing to analyse", plan.file().string()));
  const int rc_m = movies ? render_movies(plan, e) : 0;
  if (movies) fmt::print("movies {}\n", rc_m == 0 ? "ok" : fmt::format("failed ({})", rc_m));
  if (json && movies) (*json)["movies"] = {{"dir", (plan.dir / "movies").string()}, {"status", rc_m}};
  if (m.analyze_status != 0 || m.figures_status != 0 || rc_m != 0) throw ExitCode{1};
  if (require_all && m.finished < m.items.size())
    throw Error(fmt::format("{} of {} runs are not finished", m.items.size() - m.finished, m.items.size()));
}

// `json` (for --json) gets the summary of what was done; nullptr: text only.
void reproduce(ReproduceOptions& opt, nlohmann::json* json) {
  const sweep::ExecOptions e = exec_options(opt);
  if (opt.task || opt.merge_only || (opt.print_commands && !opt.plan_only)) {
    const sweep::Plan plan = sweep::read_plan(opt.spec.out_dir);
    if (opt.print_commands) {
      for (const auto& it : plan.items)
        fmt::print("{}\n", sweep::shell_command(e.executable, sweep::run_arguments(plan, it)));
      if (json) *json = sweep_json(plan, {}, true, e.executable);
      return;
    }
    if (opt.merge_only) return merge(plan, e, false, opt.movies, json);
    const std::size_t i = *opt.task;
    if (i >= plan.items.size())
      throw Error(fmt::format("--task {}: the plan {} has items 0 to {}", i, plan.file().string(), plan.items.size() - 1));
    auto task_json = [&] {
      if (!json) return;
      *json = sweep_json(plan, {}, false, e.executable);
      (*json)["task"] = i;
    };
    if (sweep::finished(sweep::inspect(plan, plan.items[i]).state)) {
      fmt::print(stderr, "hopper reproduce: {} ({}) is finished already\n", plan.items[i].output.string(),
                 plan.items[i].label());
      sweep::RunClaim::clear_stale(plan.items[i].output);
      return task_json();
    }
    StopSignals signals;
    sweep::ExecOptions one = e;
    one.jobs = 1;
    check(plan, sweep::run_local(plan, {i}, one));
    return task_json();
  }

  opt.spec.scene = opt.scene.empty() ? default_scene() : fs::path(opt.scene);
  if (const int n = sweep::srun_tasks_without_mpi())
    throw Error(fmt::format(
        "srun started {} tasks without an MPI plugin (--mpi=none, Slurm's default), so each would run the whole "
        "sweep: use `srun --mpi=pmix` (what Open MPI needs), or a job array of `hopper reproduce --task I` "
        "(docs/running-on-a-cluster.md)",
        n));
  // Under mpirun/srun every rank builds the same plan; only rank 0 writes it
  // (the ranks' run() calls come after MPI_Init, which says which is which).
  const bool mpi = sweep::mpi_launched() && (sweep::mpi_built() || sweep::mpi_launch_size() > 1);
  if (mpi && !sweep::mpi_built()) sweep::run_mpi({}, {}, {});  // throws: says how to get an MPI build
  const sweep::Plan plan = sweep::make_plan(opt.spec);
  std::string note;
  const char* rank_env = std::getenv("OMPI_COMM_WORLD_RANK") ? std::getenv("OMPI_COMM_WORLD_RANK")
                         : std::getenv("PMIX_RANK")           ? std::getenv("PMIX_RANK")
                                                              : std::getenv("PMI_RANK");
  const bool root = !mpi || !rank_env || std::string(rank_env) == "0";
  if (root) {
    sweep::write_plan(plan, &note);
    if (!note.empty()) fmt::print(stderr, "hopper reproduce: {}\n", note);
  }
  if (opt.plan_only) {
    fmt::print("plan of {} runs written to {}\n", plan.items.size(), plan.file().string());
    if (opt.print_commands)
      for (const auto& it : plan.items)
        fmt::print("{}\n", sweep::shell_command(e.executable, sweep::run_arguments(plan, it)));
    if (json) *json = sweep_json(plan, {}, opt.print_commands, e.executable);
    return;
  }
  std::vector<std::size_t> todo = sweep::pending_items(plan);
  if (root)
    for (const auto& it : plan.items)
      if (std::find(todo.begin(), todo.end(), it.index) == todo.end()) {
        fmt::print(stderr, "hopper reproduce: {} is complete, skipping\n", it.output.string());
        sweep::RunClaim::clear_stale(it.output);
      }
  StopSignals signals;
  if (mpi) {
    const sweep::MpiResult r = sweep::run_mpi(plan, todo, e);
    if (!r.is_root) return;
    fmt::print(stderr, "hopper reproduce: {} runs on {} ranks; ranks busy {:.1f} % of the time; {:.1f} s CPU in runs\n",
               todo.size(), r.ranks, 100 * r.busy_fraction, r.cpu_seconds);
    check(plan, r.report);
  } else {
    check(plan, sweep::run_local(plan, todo, e));
  }
  merge(plan, e, true, opt.movies, json);
}

// With --json the text goes to stderr and the summary, once filled in, to stdout, also when the
// sweep then fails (a run or the analysis did not finish): a script sees which.
void reproduce_command(ReproduceOptions& opt) {
  if (!opt.json) return reproduce(opt, nullptr);
  nlohmann::json j;
  auto print = [&] {
    if (!j.is_null()) fmt::print("{}\n", j.dump(2));
  };
  try {
    StdoutToStderr redirect;
    reproduce(opt, &j);
  } catch (...) {
    print();
    throw;
  }
  print();
}

}  // namespace

void add_reproduce_command(CLI::App& app) {
  auto opt = std::make_shared<ReproduceOptions>();
  auto* cmd = app.add_subcommand("reproduce", "Run the paper's sweep of openings, then analyze and draw figures");
  cmd->add_option("--scene", opt->scene, "Base scene (default: the installed scenes/paper.toml)");
  cmd->add_option("--openings", opt->spec.openings, "Openings A to run (comma separated)")->delimiter(',');
  cmd->add_option("--seeds", opt->spec.seeds, "Seeds to run for each opening (comma separated)")->delimiter(',');
  cmd->add_option("--duration", opt->spec.duration, "Simulated time per run (default: the scene's; discard = half)");
  cmd->add_option("--stop-clogged", opt->spec.stop_clogged,
                  "End a run when no disk has left for this long (a clogged hopper; analysis leaves it out); 0 = never")
      ->capture_default_str();
  cmd->add_option("-o,--output", opt->spec.out_dir, "Sweep directory: plan.json, runs/, tables/, figures/, report.md")
      ->required();
  cmd->add_option("-j,--jobs", opt->jobs, "Runs at once (default: the number of cores; each run uses one)")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  cmd->add_flag("--movies", opt->movies,
                "Also render movies/<run>.mp4 for every finished run and movies/sweep.mp4 with the openings side by side");
  cmd->add_flag("-q,--quiet", opt->quiet, "No progress lines from the runs (always quiet with --jobs > 1)");
  cmd->add_flag("--json", opt->json,
                "Print the summary as JSON on stdout: the plan, every run's state and the merge's outputs "
                "(the runs' and the analysis' own text goes to stderr)");
  auto* plan = cmd->add_flag("--plan", opt->plan_only, "Only write DIR/plan.json (every run: scene, overrides, seed, output)");
  cmd->add_flag("--print-commands", opt->print_commands,
                "Print one self-contained `hopper run` line per run of DIR/plan.json (for GNU parallel or any launcher)");
  auto* task = cmd->add_option("--task", opt->task, "Run item I of DIR/plan.json (e.g. --task $SLURM_ARRAY_TASK_ID)");
  auto* merge = cmd->add_flag("--merge", opt->merge_only,
                              "Analyse the finished runs of DIR/plan.json: tables, figures, report.md (names missing ones)");
  task->excludes(plan)->excludes(merge);
  merge->excludes(plan);
  cmd->callback([opt] { reproduce_command(*opt); });
}

}  // namespace hopperflow::app
