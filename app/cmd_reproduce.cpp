// `hopper reproduce [--openings 4,5,6,7,8] [--seeds 1] [--duration T] -o DIR`:
// the paper's sweep of openings. Runs each (opening, seed) with `hopper run`
// (skipping runs whose complete file exists), then `hopper analyze` and
// `hopper figures` on all of them. Every step re-invokes this executable,
// so a step's failure or Ctrl-C is reported by that step itself.
#include <fmt/core.h>
#include <fmt/ranges.h>
#include <spawn.h>
#include <sys/wait.h>

#include <filesystem>

#include "app/commands.h"
#include "core/error.h"
#include "io/run_reader.h"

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
};

// Runs `hopper <args...>` and waits; returns its exit status (128+n if killed by signal n).
int run_self(const std::vector<std::string>& args) {
  std::vector<std::string> all{"/proc/self/exe"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  fmt::print(stderr, "hopper reproduce: hopper {}\n", fmt::join(args, " "));
  pid_t pid = 0;
  if (int err = posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ))
    throw Error(fmt::format("cannot start hopper {}: {}", args.empty() ? "" : args[0], std::strerror(err)));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

// True if `p` is a complete run of this opening, seed and duration (0 = any).
bool complete_run_exists(const fs::path& p, double opening, std::uint64_t seed, double duration) {
  if (!fs::exists(p)) return false;
  try {
    io::RunReader run(p);
    const SceneDesc& s = run.scene();
    return run.status().complete && s.opening == opening && s.seed == seed &&
           (duration <= 0 || s.duration == duration);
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
  for (double a : opt.openings)
    for (std::uint64_t seed : opt.seeds) {
      fs::path out = runs / fmt::format("A{:g}_seed{}.h5", a, seed);
      files.push_back(out.string());
      if (complete_run_exists(out, a, seed, opt.duration)) {
        fmt::print(stderr, "hopper reproduce: {} is complete, skipping\n", out.string());
        continue;
      }
      std::vector<std::string> args{"run", opt.scene, "-o", out.string(),
                                    "--set", fmt::format("hopper.opening={}", a),
                                    "--set", fmt::format("run.seed={}", seed),
                                    // one name per opening: seeds of an opening are one ensemble
                                    "--set", fmt::format("name=\"A{:g}\"", a),
                                    "--set", fmt::format("run.stop_when_clogged={}", opt.stop_clogged)};
      if (opt.duration > 0) {
        args.insert(args.end(), {"--set", fmt::format("run.duration={}", opt.duration), "--set",
                                 fmt::format("analysis.discard={}", opt.duration / 2)});
      }
      if (opt.quiet) args.push_back("--quiet");
      int rc = run_self(args);
      if (rc == 130) throw ExitCode{130};
      if (rc != 0) throw Error(fmt::format("hopper run for opening {:g}, seed {} failed (exit status {})", a, seed, rc));
    }
  std::vector<std::string> analyze{"analyze"}, figures{"figures"};
  analyze.insert(analyze.end(), files.begin(), files.end());
  figures.insert(figures.end(), files.begin(), files.end());
  analyze.insert(analyze.end(), {"-o", (fs::path(opt.out_dir) / "tables").string()});
  figures.insert(figures.end(), {"-o", (fs::path(opt.out_dir) / "figures").string()});
  int rc_a = run_self(analyze);
  if (rc_a == 130) throw ExitCode{130};
  int rc_f = run_self(figures);
  if (rc_f == 130) throw ExitCode{130};
  fmt::print("hopper reproduce: {} runs in {}; analyze {}, figures {}\n", files.size(), runs.string(),
             rc_a == 0 ? "ok" : fmt::format("failed ({})", rc_a), rc_f == 0 ? "ok" : fmt::format("failed ({})", rc_f));
  if (rc_a != 0 || rc_f != 0) throw ExitCode{1};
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
  cmd->add_flag("-q,--quiet", opt->quiet, "No progress lines from the runs");
  cmd->callback([opt] { reproduce(*opt); });
}

}  // namespace hopperflow::app
