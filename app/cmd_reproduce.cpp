// `hopper reproduce [--openings 4,5,6,7,8] [--seeds 1] [--duration T] [--jobs K] -o DIR`:
// the paper's sweep of openings. Runs each (opening, seed) with `hopper run`
// (skipping runs whose complete file exists), up to K at once (one engine
// per core), then `hopper analyze` and `hopper figures` on all of them (and
// with --movies `hopper render` of each and of all side by side).
// Every step re-invokes this executable, so a step's failure or Ctrl-C is
// reported by that step itself.
#include <fmt/core.h>
#include <fmt/ranges.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <thread>

#include "app/commands.h"
#include "app/stop_signals.h"
#include "core/error.h"
#include "io/run_reader.h"
#include "scene/scene_parser.h"
#include "scene/scene_values.h"

extern char** environ;

namespace hopperflow::app {
namespace {
namespace fs = std::filesystem;

struct ReproduceOptions {
  std::string scene = "scenes/paper.toml";
  std::vector<double> openings{4, 5, 6, 7, 8};
  std::vector<std::uint64_t> seeds{1};
  double duration = 0;  // 0 = the scene's
  double stop_clogged = 10;  // run.stop_when_clogged for every run (= analyze's --clog-time): a clogged hopper ends its run
  std::string out_dir;
  bool quiet = false;
  bool movies = false;  // a movie per run and the comparison movie of the sweep
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());  // runs at once
};

// Starts `hopper <args...>` (printing the command line) and returns its pid.
pid_t spawn_self(const std::vector<std::string>& args) {
  std::vector<std::string> all{"/proc/self/exe"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  fmt::print(stderr, "hopper reproduce: hopper {}\n", fmt::join(args, " "));
  pid_t pid = 0;
  if (int err = posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ))
    throw Error(fmt::format("cannot start hopper {}: {}", args.empty() ? "" : args[0], std::strerror(err)));
  return pid;
}

// A child's exit status (128+n if killed by signal n).
int exit_status(int status) {
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

// Runs `hopper <args...>` and waits; returns its exit status.
int run_self(const std::vector<std::string>& args) {
  const pid_t pid = spawn_self(args);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return exit_status(status);
}

struct PendingRun {
  std::vector<std::string> args;
  std::string label;  // "opening 5, seed 1"
};

// Runs the pending runs, up to `jobs` at once. On SIGINT/SIGTERM it starts no
// more, passes the signal on (a Ctrl-C reaches the children anyway, a `kill`
// of this process does not) and waits for the running ones to finish their
// files. Throws ExitCode{130} if interrupted, Error naming the first failed
// run otherwise.
void run_all(const std::vector<PendingRun>& todo, unsigned jobs) {
  StopSignals signals;
  std::map<pid_t, std::string> running;
  std::size_t next = 0;
  int failed_rc = 0;
  std::string failed;
  bool interrupted = false, forwarded = false;
  while (next < todo.size() || !running.empty()) {
    while (!interrupted && failed_rc == 0 && !StopSignals::flag() && next < todo.size() && running.size() < jobs) {
      running.emplace(spawn_self(todo[next].args), todo[next].label);
      ++next;
    }
    if (StopSignals::flag() && !forwarded) {
      for (const auto& [pid, label] : running) kill(pid, StopSignals::signal());
      forwarded = interrupted = true;
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw Error(fmt::format("hopper reproduce: waiting for the runs failed: {}", std::strerror(errno)));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const int rc = exit_status(status);
    if (rc == 128 + SIGINT || rc == 128 + SIGTERM) interrupted = true;  // hopper run exits 130 on either
    else if (rc != 0 && failed_rc == 0) failed_rc = rc, failed = it->second;
    if (rc == 0) fmt::print(stderr, "hopper reproduce: run for {} done\n", it->second);
    else if (interrupted) fmt::print(stderr, "hopper reproduce: run for {} stopped\n", it->second);
    else
      fmt::print(stderr, "hopper reproduce: run for {} failed (exit status {}){}\n", it->second, rc,
                 running.size() > 1 ? "; waiting for the runs still going" : "");
    running.erase(it);
  }
  if (interrupted) throw ExitCode{130};
  if (failed_rc != 0) throw Error(fmt::format("hopper run for {} failed (exit status {})", failed, failed_rc));
}

// True if `p` is a complete run of exactly the scene this sweep would run
// there (every parsed value alike: base scene, opening, seed, duration, ...),
// so a sweep resumed with another base scene or funnel does not reuse it.
bool complete_run_exists(const fs::path& p, const SceneDesc& expected) {
  if (!fs::exists(p)) return false;
  try {
    io::RunReader run(p);
    return run.status().complete && scene::scene_to_toml(run.scene()) == scene::scene_to_toml(expected);
  } catch (const Error&) {
    return false;  // damaged or foreign: run it again
  }
}

void reproduce(const ReproduceOptions& opt) {
  if (!fs::exists(opt.scene)) throw Error(fmt::format("{}: scene file not found (--scene)", opt.scene));
  if (!(opt.stop_clogged >= 0)) throw Error(fmt::format("--stop-clogged = {:g} must be >= 0 (0 = never)", opt.stop_clogged));
  fs::path runs = fs::path(opt.out_dir) / "runs";
  fs::create_directories(runs);
  std::vector<std::string> files;
  std::vector<PendingRun> todo;
  for (double a : opt.openings)
    for (std::uint64_t seed : opt.seeds) {
      fs::path out = runs / fmt::format("A{:g}_seed{}.h5", a, seed);
      files.push_back(out.string());
      std::vector<std::string> sets{fmt::format("hopper.opening={}", a), fmt::format("run.seed={}", seed),
                                    // one name per opening: seeds of an opening are one ensemble
                                    fmt::format("name=\"A{:g}\"", a),
                                    fmt::format("run.stop_when_clogged={}", opt.stop_clogged)};
      if (opt.duration > 0) {
        sets.push_back(fmt::format("run.duration={}", opt.duration));
        sets.push_back(fmt::format("analysis.discard={}", opt.duration / 2));
      }
      // The scene this run would be (a bad scene or opening fails here, before any run).
      if (complete_run_exists(out, scene::parse_scene_file(opt.scene, sets))) {
        fmt::print(stderr, "hopper reproduce: {} is complete, skipping\n", out.string());
        continue;
      }
      // Not complete for this scene: an interrupted .part or another scene's run is redone.
      std::vector<std::string> args{"run", opt.scene, "-o", out.string(), "--force"};
      for (const auto& s : sets) args.insert(args.end(), {"--set", s});
      // Progress lines of runs side by side would overwrite each other.
      if (opt.quiet || opt.jobs > 1) args.push_back("--quiet");
      todo.push_back({std::move(args), fmt::format("opening {:g}, seed {}", a, seed)});
    }
  run_all(todo, opt.jobs);
  std::vector<std::string> analyze{"analyze"}, figures{"figures"};
  analyze.insert(analyze.end(), files.begin(), files.end());
  figures.insert(figures.end(), files.begin(), files.end());
  analyze.insert(analyze.end(), {"-o", (fs::path(opt.out_dir) / "tables").string()});
  figures.insert(figures.end(), {"-o", (fs::path(opt.out_dir) / "figures").string()});
  int rc_a = run_self(analyze);
  if (rc_a == 130) throw ExitCode{130};
  int rc_f = run_self(figures);
  if (rc_f == 130) throw ExitCode{130};
  int rc_m = 0;
  if (opt.movies) {
    const fs::path movies = fs::path(opt.out_dir) / "movies";
    fs::create_directories(movies);
    for (const auto& f : files) {
      rc_m = std::max(rc_m, run_self({"render", f, "-o", (movies / fs::path(f).stem()).string() + ".mp4", "-q"}));
      if (rc_m == 130) throw ExitCode{130};
    }
    std::vector<std::string> compare{"render"};
    compare.insert(compare.end(), files.begin(), files.end());
    compare.insert(compare.end(), {"-o", (movies / "sweep.mp4").string(), "-q"});
    rc_m = std::max(rc_m, run_self(compare));
    if (rc_m == 130) throw ExitCode{130};
  }
  fmt::print("hopper reproduce: {} runs in {}; analyze {}, figures {}{}\n", files.size(), runs.string(),
             rc_a == 0 ? "ok" : fmt::format("failed ({})", rc_a), rc_f == 0 ? "ok" : fmt::format("failed ({})", rc_f),
             !opt.movies ? "" : rc_m == 0 ? ", movies ok" : fmt::format(", movies failed ({})", rc_m));
  if (rc_a != 0 || rc_f != 0 || rc_m != 0) throw ExitCode{1};
}

}  // namespace

void add_reproduce_command(CLI::App& app) {
  auto opt = std::make_shared<ReproduceOptions>();
  auto* cmd = app.add_subcommand("reproduce", "Run the paper's sweep of openings, then analyze and draw figures");
  cmd->add_option("--scene", opt->scene, "Base scene (default scenes/paper.toml)");
  cmd->add_option("--openings", opt->openings, "Openings A to run (comma separated)")->delimiter(',');
  cmd->add_option("--seeds", opt->seeds, "Seeds to run for each opening (comma separated)")->delimiter(',');
  cmd->add_option("--duration", opt->duration, "Simulated time per run (default: the scene's; discard = half)");
  cmd->add_option("--stop-clogged", opt->stop_clogged,
                  "End a run when no disk has left for this long (a clogged hopper; analysis leaves it out); 0 = never")
      ->capture_default_str();
  cmd->add_option("-o,--output", opt->out_dir, "Output directory: runs/, tables/, figures/")->required();
  cmd->add_option("-j,--jobs", opt->jobs, "Runs at once (default: the number of cores; each run uses one)")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  cmd->add_flag("--movies", opt->movies,
                "Also render movies/<run>.mp4 for every run and movies/sweep.mp4 with the openings side by side");
  cmd->add_flag("-q,--quiet", opt->quiet, "No progress lines from the runs (always quiet with --jobs > 1)");
  cmd->callback([opt] { reproduce(*opt); });
}

}  // namespace hopperflow::app
