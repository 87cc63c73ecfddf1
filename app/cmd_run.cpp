// `hopper run SCENE -o OUT.h5 [--set key=value ...] [--quiet]`: simulate a
// scene and write its run file. SIGINT/SIGTERM stop at the last complete
// window and leave OUT.h5.part, readable and marked incomplete (exit 130);
// every run.checkpoint_every the state goes to OUT.h5.part.ckpt, and
// `hopper run --resume OUT.h5.part` continues from the last one (also after
// SIGKILL) to the very file an uninterrupted run writes. `--continue` makes a
// command safe to repeat: it resumes its .part, or does nothing for a run
// already complete.
#include <fmt/core.h>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "app/commands.h"
#include "app/stop_signals.h"
#include "core/build_info.h"
#include "core/error.h"
#include "io/checkpoint_file.h"
#include "io/run_reader.h"
#include "engine/simulation.h"
#include "io/run_writer.h"
#include "scene/scene_check.h"
#include "scene/scene_parser.h"
#include "scene/scene_values.h"

namespace hopperflow::app {
namespace {

std::string duration_text(double seconds) {
  if (!(seconds >= 0) || seconds > 1e8) return "?";
  auto s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) return fmt::format("{}h{:02}m", s / 3600, s / 60 % 60);
  if (s >= 60) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

// One progress line on stderr: '\r'-updated on a terminal, plain lines otherwise.
class ProgressLine {
 public:
  explicit ProgressLine(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) == 1) {}
  void show(const engine::Progress& p) {
    if (quiet_) return;
    double eta = p.sim_time > 0 ? (p.duration - p.sim_time) * p.wall_seconds / p.sim_time : -1;
    std::string line = fmt::format("t = {:.1f} / {:g} ({:.0f}%)  {:.2f} M events/s  {:.3g} collisions  ETA {}",
                                   p.sim_time, p.duration, 100 * p.sim_time / p.duration,
                                   p.events_per_second / 1e6, static_cast<double>(p.collisions), duration_text(eta));
    if (tty_) fmt::print(stderr, "\r{:<90}", line), shown_ = true;
    else fmt::print(stderr, "{}\n", line);
    std::fflush(stderr);
  }
  void end() {
    if (shown_) fmt::print(stderr, "\n");
    shown_ = false;
  }

 private:
  bool quiet_, tty_, shown_ = false;
};

// Watches the exits of a hopper. A jammed pile (an arch over the opening) is
// a physical outcome (small openings jam, paper §III), not an engine fault,
// but it keeps making very many slow collisions: warn once after 10 time units
// without an exit, and with run.stop_when_clogged = T > 0 ask the run to stop
// after T (the run then ends as complete, with stop reason "clogged ...").
class JamWatch {
 public:
  JamWatch(const SceneDesc& scene, bool quiet)
      : outlet_(scene.has_outlet()),
        quiet_(quiet),
        opening_(scene.opening),
        stop_after_(scene.stop_when_clogged) {}
  // Returns true when the run should stop because the hopper clogged.
  bool see(const Frame& f, ProgressLine& progress) {
    if (!outlet_ || clogged_) return clogged_;
    const double end = f.time + f.tau;  // exits are counted up to the end of the window
    // Exits or reflections: with hopper.reflect_probability = 1 no disk ever exits.
    const std::uint64_t at_outlet = f.diag.exits + f.diag.reflections;
    if (at_outlet != at_outlet_) at_outlet_ = at_outlet, since_ = end;
    const double quiet_for = end - since_;
    if (stop_after_ > 0 && quiet_for >= stop_after_ - 1e-9) {
      clogged_ = true;
      reason_ = fmt::format("{}: no disk left the hopper after t = {:.4g} (run.stop_when_clogged = {:g})",
                            io::RunStatus::kClogged, since_, stop_after_);
      return true;
    }
    if (!quiet_ && !warned_ && quiet_for >= kWarnTime) {
      progress.end();
      fmt::print(stderr,
                 "hopper run: warning: no disk has left through the opening since t = {:.1f}: the hopper has "
                 "probably jammed (opening A = {:g}); a jammed pile keeps making many slow collisions. "
                 "Ctrl-C keeps the frames so far; run.stop_when_clogged = T ends such a run after T.\n",
                 since_, opening_);
      warned_ = true;
    }
    return false;
  }
  bool clogged() const { return clogged_; }
  const std::string& reason() const { return reason_; }
  io::WatchState state() const { return {since_, at_outlet_, warned_}; }
  void restore(const io::WatchState& w) {
    since_ = w.quiet_since;
    at_outlet_ = w.at_outlet;
    warned_ = w.warned;
  }

 private:
  static constexpr double kWarnTime = 10.0;  // time units without an exit
  bool outlet_, quiet_, warned_ = false, clogged_ = false;
  double opening_, stop_after_, since_ = 0.0;
  std::uint64_t at_outlet_ = 0;
  std::string reason_;
};

io::RunStatus status_of(const engine::RunStats& st) {
  io::RunStatus s;
  s.frames = st.frames;
  s.sim_time = st.sim_time;
  s.events = st.events;
  s.collisions = st.collisions;
  s.wall_seconds = st.wall_seconds;
  s.stop_reason = st.stop_reason;
  return s;
}

struct RunOptions {
  std::string scene_path, output;
  std::vector<std::string> sets;
  std::string author;  // "Name <email>"; empty: HOPPERFLOW_AUTHOR or unknown
  std::string resume;  // OUT.h5.part to continue
  bool quiet = false, json = false, force = false, ignore_memory = false, keep_on = false;
};

namespace fs = std::filesystem;

bool same_scene(const SceneDesc& a, const SceneDesc& b) {
  return scene::scene_to_toml(a) == scene::scene_to_toml(b) && a.seed == b.seed;
}

// An interrupted run that may be continued: its scene and, if one was
// taken, its last checkpoint (checked against the .part and this program).
struct Continuation {
  fs::path part, out;
  SceneDesc scene;
  std::optional<io::Checkpoint> checkpoint;  // none: run again from t = 0
};

// Reads and checks everything --resume needs; writes nothing. Throws Error
// naming the file and what is wrong.
Continuation load_continuation(const fs::path& part) {
  Continuation c;
  c.part = part;
  const std::string name = part.string();
  if (part.extension() != ".part")
    throw Error(fmt::format("{}: --resume takes an interrupted run's OUT.h5.part", name));
  c.out = part.parent_path() / part.stem();
  std::error_code ec;
  if (!fs::exists(part, ec)) throw Error(fmt::format("{}: no such file: nothing to resume", name));
  if (fs::exists(c.out, ec))
    throw Error(fmt::format("{}: {} exists: the run was completed; nothing to resume", name, c.out.string()));
  io::Creator creator;
  try {
    io::RunReader part_file(part);
    if (part_file.status().complete) throw Error("is marked complete");
    c.scene = part_file.scene();
    creator = part_file.creator();
  } catch (const Error& e) {
    throw Error(fmt::format("{}: cannot be resumed: {}", name, e.what()));
  }
  const fs::path ckpt = io::checkpoint_path(part);
  if (!fs::exists(ckpt, ec)) return c;
  io::Checkpoint k = io::read_checkpoint(ckpt);
  const std::string mine = version_with_commit();
  const std::string where = ckpt.string();
  if (k.version != mine)
    throw Error(fmt::format("{}: written by hopperflow {}, this is {}: another build may change the trajectory at "
                            "round-off; resume it with the program that started the run, or run it again from the "
                            "start (--force)",
                            where, k.version, mine));
  if (creator.version != k.version)
    throw Error(fmt::format("{}: written by hopperflow {}, but {} by {}: the checkpoint belongs to another run file",
                            where, k.version, name, creator.version));
  SceneDesc scene;
  try {
    scene = scene::parse_scene_text(k.scene_toml, where);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: damaged scene text: {}", where, e.what()));
  }
  if (!same_scene(scene, c.scene) || k.seed != c.scene.seed)
    throw Error(fmt::format("{}: its scene or seed differs from {}'s: the checkpoint belongs to another run", where,
                            name));
  c.scene = std::move(scene);
  c.checkpoint = std::move(k);
  return c;
}

// Test hook: HOPPERFLOW_TEST_KILL_PARENT_AFTER_CHECKPOINT=K makes the run SIGKILL its parent (the
// sweep's executor, e.g. an MPI rank) right after its K-th checkpoint, as a lost rank would die.
void kill_parent_if_asked(std::int64_t checkpoints) {
  const char* k = std::getenv("HOPPERFLOW_TEST_KILL_PARENT_AFTER_CHECKPOINT");
  if (k && checkpoints == std::atoll(k)) kill(getppid(), SIGKILL);
}

// Simulates `sim` to the end of its scene, appending to `writer` and taking
// checkpoints; closes the file as complete or incomplete and reports.
// `before`: what a continued run did before its checkpoint (zero for a new run).
struct Before {
  double wall_seconds = 0.0;
  std::int64_t frames = 0;
  std::uint64_t events = 0, collisions = 0;
};

void simulate(const RunOptions& opt, const SceneDesc& scene, const std::string& scene_label, engine::Simulation& sim,
              io::RunWriter& writer, JamWatch& jam, const Before& before, const fs::path& out) {
  const double wall_before = before.wall_seconds;
  Diagnostics last;
  ProgressLine progress(opt.quiet);
  engine::RunStats stats;
  const fs::path ckpt = io::checkpoint_path(writer.temp_path());
  const std::string scene_text = io::RunWriter::stored_scene_text(scene);
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t checkpoints = 0;
  double checkpoint_seconds = 0.0;  // wall time in the sink: flush, fsync, the checkpoint's write
  sim.set_checkpoint_sink([&](const EngineState& state) {
    if (jam.clogged()) return;  // the run ends at this very frame
    const auto c0 = std::chrono::steady_clock::now();
    io::Checkpoint c;
    c.version = version_with_commit();
    c.scene_toml = scene_text;
    c.seed = scene.seed;
    c.wall_seconds = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    c.engine = state;
    c.writer = writer.checkpoint();  // the frames on disk first, then the checkpoint naming them
    c.watch = jam.state();
    io::write_checkpoint(ckpt, c);
    ++checkpoints;
    kill_parent_if_asked(checkpoints);
    checkpoint_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
  });
  {
    StopSignals signals;
    try {
      stats = sim.run(
          [&](const Frame& f) {
            writer.append(f), last = f.diag;
            if (jam.see(f, progress)) StopSignals::flag() = true;  // the engine stops at its next check (this frame's tick)
          },
          &StopSignals::flag(), [&](const engine::Progress& p) { progress.show(p); });
    } catch (const Error& e) {
      progress.end();
      io::RunStatus st;
      st.stop_reason = e.what();
      writer.close_incomplete(st);
      throw Error(fmt::format("{}\nhopper run: the frames before the failure are in {}", e.what(),
                              writer.temp_path().string()));
    }
  }
  progress.end();
  const double rate = stats.wall_seconds > 0 ? static_cast<double>(stats.events) / stats.wall_seconds : 0;
  stats.frames += before.frames;  // the whole run's, as the file holds them
  stats.events += before.events;
  stats.collisions += before.collisions;
  io::RunStatus status = status_of(stats);
  status.wall_seconds += wall_before;
  // A hopper that clogged and was stopped for it (run.stop_when_clogged) has
  // ended as its scene asked: a complete run, its reason recorded in the file.
  const bool clogged = jam.clogged() && StopSignals::signal() == 0;
  if (clogged) status.stop_reason = jam.reason();
  bool complete = clogged || (!stats.interrupted && stats.sim_time >= scene.duration - 0.5 * scene.tau);
  if (!complete) {
    if (status.stop_reason.empty()) status.stop_reason = StopSignals::signal() ? "signal" : "stopped early";
    writer.close_incomplete(status);
    std::error_code ec;
    fmt::print(stderr, "hopper run: stopped at t = {:.2f} of {:g} ({}); the finished frames are in {} (marked incomplete){}\n",
               stats.sim_time, scene.duration, status.stop_reason, writer.temp_path().string(),
               fs::exists(ckpt, ec) ? fmt::format("; hopper run --resume {} continues it", writer.temp_path().string()) : "");
    if (StopSignals::signal()) throw ExitCode{130};
    throw Error(fmt::format("run of {} did not complete: {}", scene_label, status.stop_reason));
  }
  std::error_code rm, size_ec;
  std::uintmax_t checkpoint_bytes = checkpoints > 0 ? fs::file_size(ckpt, size_ec) : 0;
  if (size_ec) checkpoint_bytes = 0;
  writer.finish(status);
  fs::remove(ckpt, rm);  // the run is complete: nothing to resume
  fs::remove(ckpt.string() + ".tmp", rm);
  if (clogged)
    fmt::print(stderr, "hopper run: {}; stopped at t = {:.2f} of {:g}, {} frames in {}\n", jam.reason(), stats.sim_time,
               scene.duration, stats.frames, out.string());

  std::error_code ec;
  auto bytes = std::filesystem::file_size(out, ec);
  if (opt.json) {
    const nlohmann::json j = {
        {"output", out.string()},      {"scene", scene.name},        {"scene_file", scene_label},
        {"particles", scene.n},        {"seed", scene.seed},         {"complete", true},
        {"stop_reason", status.stop_reason}, {"clogged", clogged},   {"sim_time", stats.sim_time},
        {"frames", stats.frames},      {"collisions", stats.collisions}, {"events", stats.events},
        {"wall_seconds", stats.wall_seconds}, {"events_per_second", rate}, {"exits", last.exits},
        {"reflections", last.reflections}, {"reinsertions", last.reinsertions},
        {"file_bytes", ec ? std::uintmax_t{0} : bytes}, {"checkpoints", checkpoints},
        {"checkpoint_seconds", checkpoint_seconds}, {"checkpoint_bytes", checkpoint_bytes}};
    fmt::print("{}\n", j.dump(2));
    return;
  }
  if (opt.quiet) return;
  fmt::print(
      "hopper run: scene '{}' ({} disks, W = {:g}, H = {:g}, {}, seed {}): simulated {:g} time units in "
      "{} frames with {} collisions and {} events in {:.1f} s ({:.2f} M events/s); {} exits, {} reflections, "
      "{} re-insertions; wrote {} ({:.1f} MB).\n",
      scene.name, scene.n, scene.width, scene.height,
      scene.base == BaseKind::Hopper && !scene.periodic_y
          ? fmt::format("opening {:g}{}", scene.opening,
                        scene.funnel_angle > 0 ? fmt::format(", funnel walls at {:g} deg", scene.funnel_angle) : "")
          : "closed base",
      scene.seed, stats.sim_time, stats.frames,
      stats.collisions, stats.events, stats.wall_seconds, rate / 1e6, last.exits, last.reflections, last.reinsertions,
      out.string(), static_cast<double>(bytes) / 1e6);
}

// A run from t = 0 of `scene` (parsed from `scene_label`) into `out`.
void run_fresh(const RunOptions& opt, const SceneDesc& scene, const std::string& scene_label, const fs::path& out,
               bool force) {
  const io::Author author = opt.author.empty() ? io::Author::from_environment() : io::Author::parse(opt.author);
  // Allowed (an elastic gas needs it), but with dissipation it removes the
  // model's guard against inelastic collapse: say so before a run that may crawl.
  if (scene.u_cut == 0 && (scene.restitution < 1 || scene.wall_normal < 1))
    fmt::print(stderr,
               "hopper run: note: {}: collisions.u_cut = 0 with {} < 1 lets a dense pile collapse "
               "inelastically (ever more collisions per time unit: the run may crawl); the model's cutoff is "
               "u_cut > 0 (paper: 1e-3)\n",
               scene_label,
               scene.restitution < 1 ? fmt::format("collisions.restitution = {}", scene.restitution)
                                     : fmt::format("collisions.wall_normal = {}", scene.wall_normal));
  if (!opt.ignore_memory) {
    try {
      scene::check_memory(scene, scene::machine_memory());
    } catch (const Error& e) {
      throw Error(fmt::format("{}: {} (--ignore-memory runs it anyway)", scene_label, e.what()));
    }
  }
  // The engine's own checks (disks that do not fit, a periodic box too narrow
  // for its cell grid) are scene errors too: say which file they come from.
  engine::Simulation sim = [&] {
    try {
      return engine::Simulation(scene);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: {}", scene_label, e.what()));
    }
  }();
  // Fails here, before simulating, if unwritable or claimed by another run.
  io::RunWriter writer(out, scene, sim.radius(), sim.species(), force, author);
  std::error_code ec;
  fs::remove(io::checkpoint_path(writer.temp_path()), ec);  // an earlier run's, now replaced
  JamWatch jam(scene, opt.quiet);
  simulate(opt, scene, scene_label, sim, writer, jam, Before{}, out);
}

// Continues an interrupted run from its last checkpoint (from t = 0 if it has none).
void run_continued(const RunOptions& opt, const Continuation& c) {
  const std::string label = c.part.string();
  if (!c.checkpoint) {
    if (!opt.quiet)
      fmt::print(stderr, "hopper run: {} has no checkpoint yet: running it again from t = 0\n", label);
    return run_fresh(opt, c.scene, label, c.out, true);
  }
  const io::Checkpoint& k = *c.checkpoint;
  const std::string ckpt = io::checkpoint_path(c.part).string();
  engine::Simulation sim = [&] {
    try {
      return engine::Simulation(c.scene, k.engine);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: {}", ckpt, e.what()));
    }
  }();
  io::RunWriter writer(c.out, c.scene, sim.radius().size(), k.writer);
  JamWatch jam(c.scene, opt.quiet);
  jam.restore(k.watch);
  if (!opt.quiet)
    fmt::print(stderr, "hopper run: resuming {} from its checkpoint at t = {:g} (frame {} of {})\n", label,
               k.engine.time, k.engine.frame, static_cast<std::int64_t>(std::floor(c.scene.duration / c.scene.tau + 1e-9)));
  simulate(opt, c.scene, label, sim, writer, jam,
           Before{k.wall_seconds, k.engine.frame, k.engine.events, k.engine.collisions}, c.out);
}

void run_command(const RunOptions& opt) {
  // A file-size limit (ulimit -f) then fails a write with a message instead of killing the run.
  std::signal(SIGXFSZ, SIG_IGN);
  if (!opt.resume.empty()) return run_continued(opt, load_continuation(opt.resume));
  const SceneDesc scene = scene::parse_scene_file(opt.scene_path, opt.sets);
  const fs::path out(opt.output);
  if (opt.keep_on) {
    // Safe to repeat: a complete run of this scene is kept, an interrupted one continued.
    std::error_code ec;
    if (fs::exists(out, ec)) {
      try {
        io::RunReader done(out);
        if (done.status().complete && same_scene(done.scene(), scene)) {
          if (!opt.quiet) fmt::print(stderr, "hopper run: {} is complete: nothing to do\n", out.string());
          return;
        }
      } catch (const Error&) {
      }
    }
    const fs::path part = out.string() + ".part";
    if (!fs::exists(out, ec) && fs::exists(part, ec)) {
      std::optional<Continuation> c;
      try {
        c = load_continuation(part);
        if (!same_scene(c->scene, scene))
          throw Error(fmt::format("{}: holds a run of another scene than {} with these --set values", part.string(),
                                  opt.scene_path));
      } catch (const Error& e) {
        if (!opt.force) throw Error(fmt::format("{} (--force runs it again from the start)", e.what()));
        fmt::print(stderr, "hopper run: {}; running it again from the start (--force)\n", e.what());
        c.reset();
      }
      if (c) return run_continued(opt, *c);
    }
  }
  run_fresh(opt, scene, opt.scene_path, out, opt.force);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "Simulate a scene and write its H5MD run file");
  cmd->add_option("scene", opt->scene_path, "Scene file (TOML), e.g. scenes/paper.toml");
  cmd->add_option("-o,--output", opt->output, "Run file to write (written as OUT.part, renamed when complete)");
  cmd->add_option("--resume", opt->resume,
                  "Continue the interrupted run OUT.h5.part from its last checkpoint (OUT.h5.part.ckpt; from t = 0 "
                  "if it has none): the finished file is the one an uninterrupted run writes");
  cmd->add_option("--set", opt->sets, "Override a scene key: --set hopper.opening=4.5 (value parsed as TOML)")
      ->take_all()
      ->allow_extra_args(false);
  cmd->add_option("--author", opt->author,
                  "Who is responsible for the run, \"Name <email>\", stored in /h5md/author (default: "
                  "$HOPPERFLOW_AUTHOR, else marked unknown)")
      ->check(CLI::Validator(
          [](const std::string& text) -> std::string {
            try {
              io::Author::parse(text);
              return "";
            } catch (const Error& e) {
              return e.what();
            }
          },
          "\"NAME <EMAIL>\""));
  cmd->add_flag("-q,--quiet", opt->quiet, "No progress line and no summary");
  cmd->add_flag("--json", opt->json, "Print the summary as JSON on stdout (progress stays on stderr)");
  cmd->add_flag("--force", opt->force, "Replace an existing run file (or an interrupted run's .part); never any other file");
  cmd->add_flag("--continue", opt->keep_on,
                "Safe to repeat: continue OUT.h5.part if it is a run of this scene, do nothing if OUT.h5 is a "
                "complete one (with --force, anything else is run again from the start)");
  cmd->add_flag("--ignore-memory", opt->ignore_memory, "Run a scene whose memory estimate exceeds this machine's memory");
  // A scene and -o, or --resume alone: checked as the command line is parsed (usage errors).
  cmd->parse_complete_callback([opt] {
    if (!opt->resume.empty()) {
      if (!opt->scene_path.empty() || !opt->output.empty() || !opt->sets.empty())
        throw CLI::ValidationError("--resume", "takes no scene, -o or --set: the checkpoint holds the run's scene");
    } else if (opt->scene_path.empty() || opt->output.empty()) {
      throw CLI::RequiredError(opt->scene_path.empty() ? "scene (or --resume OUT.h5.part)"
                                                       : "--output (or --resume OUT.h5.part)");
    }
  });
  cmd->callback([opt] { run_command(*opt); });
}

}  // namespace hopperflow::app
