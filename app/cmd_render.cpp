// `hopper render RUN.h5 -o flow.mp4 [...]` — a movie of a run file, or with
// `--frame T` one frame as PNG; `hopper render A.h5 B.h5 ... -o sweep.mp4`:
// the runs side by side. See docs/movies-and-figures.md.
#include <fmt/core.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/existing_outputs.h"
#include "core/error.h"
#include "core/fields.h"
#include "io/run_reader.h"
#include "render/movie/comparison.h"
#include "render/movie/movie.h"

namespace hopperflow::app {
namespace {

struct RenderArgs {
  std::vector<std::string> runs;
  std::string output, size = "1920x1080", color_range = "auto", codec = "h264", layout = "dashboard",
                            color_scale = "auto", fields = "vy";
  std::vector<std::string> field_ranges;
  std::optional<double> frame, t0, t1, discard;
  bool quiet = false, chains = false, no_chains = false, no_table = false, force = false;
  render::MovieOptions movie;
};

std::pair<int, int> parse_size(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w <= 0 || h <= 0)
    throw Error(fmt::format("--size '{}' is not WIDTHxHEIGHT (e.g. 1920x1080)", s));
  return {w, h};
}

std::optional<std::pair<double, double>> parse_range(const std::string& option, const std::string& s) {
  if (s == "auto") return std::nullopt;
  double lo = 0, hi = 0;
  char comma = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%lf%c%lf%c", &lo, &comma, &hi, &extra) != 3 || comma != ',')
    throw Error(fmt::format("{} '{}' is not 'auto' or LO,HI", option, s));
  if (!(hi > lo)) throw Error(fmt::format("{} '{}': HI must be greater than LO", option, s));
  return std::pair{lo, hi};
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a <= s.size()) {
    const std::size_t b = std::min(s.find(',', a), s.size());
    if (b > a) out.push_back(s.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

void run_render(RenderArgs& a) {
  auto& m = a.movie;
  std::tie(m.width, m.height) = parse_size(a.size);
  m.color_range = parse_range("--color-range", a.color_range);
  m.color_scale = render::parse_color_scale(a.color_scale);
  m.layout = render::parse_layout(a.layout);
  m.fields = split_list(a.fields);
  for (const auto& fr : a.field_ranges) {
    const auto eq = fr.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error(fmt::format("--field-range '{}' is not NAME=LO,HI (e.g. vy=-1.5,0)", fr));
    const std::string name = fr.substr(0, eq);
    field_info(name);  // names the known fields if unknown
    m.field_range[name] = *parse_range("--field-range " + name, fr.substr(eq + 1));
  }
  if (a.chains && a.no_chains) throw Error("--chains and --no-chains contradict each other");
  if (a.chains) m.chains = true;
  if (a.no_chains) m.chains = false;
  m.panel_table = !a.no_table;
  if (a.discard) m.analysis.discard = a.discard;
  m.codec = render::parse_codec(a.codec);
  m.t0 = a.t0;
  m.t1 = a.t1;
  m.output = a.output;
  const std::string ext = std::filesystem::path(a.output).extension().string();
  if (a.frame && ext != ".png") throw Error(fmt::format("-o {}: --frame writes a PNG; name it *.png", a.output));
  if (!a.frame && ext == ".png")
    throw Error(fmt::format("-o {}: a movie is not a .png; use --frame T for one PNG or --codec png -o DIR for a PNG "
                            "sequence", a.output));
  if (m.codec == render::Codec::PNG) {
    refuse_existing_in(a.output, {"frame_"}, "movie frames", a.force, true);
  } else {
    std::vector<std::filesystem::path> outputs{a.output};
    if (!a.frame && m.panel_table) {
      const auto [csv, json] = render::panel_table_paths(a.output);
      outputs.insert(outputs.end(), {csv, json});
    }
    refuse_existing(outputs, a.force);
  }
  if (a.runs.size() > 1) {
    if (a.frame) throw Error("--frame renders one run; give one run file");
    std::vector<io::RunReader> readers;
    for (const auto& r : a.runs) readers.emplace_back(r);
    std::vector<const io::RunReader*> ptrs;
    for (const auto& r : readers) ptrs.push_back(&r);
    const bool tty = !a.quiet && isatty(fileno(stderr));
    const auto rep = render::render_comparison(ptrs, m, [&](std::int64_t done, std::int64_t total) {
      if (tty && (done % 25 == 0 || done == total)) fmt::print(stderr, "\rframe {} / {}", done, total);
    });
    if (tty) fmt::print(stderr, "\n");
    if (!a.quiet)
      fmt::print("hopper render: wrote {} ({} runs side by side, {} frames, t = {:g} .. {:g}; {:.1f} frames/s, "
                 "{:.1f} ms CPU per frame; disk colours {})\n",
                 a.output, a.runs.size(), rep.frames, rep.t0, rep.t1, rep.frames_per_second,
                 1e3 * rep.cpu_seconds / rep.frames, render::describe(rep.colors.disks));
    return;
  }
  io::RunReader run(a.runs.front());
  if (a.frame) {
    const auto rep = render::render_snapshot(run, *a.frame, a.output, m);
    if (!a.quiet) fmt::print("hopper render: wrote {} (t = {}, {}x{}, renderer {})\n", a.output, rep.t0, m.width + (m.width & 1),
                             m.height + (m.height & 1), rep.renderer);
    return;
  }
  const auto& traj = run.trajectory_frames();
  if (!a.quiet && traj.size() > 1) {
    const double stored = run.frame_times()[traj[1]] - run.frame_times()[traj[0]];
    if (1.0 / m.frames_per_time < 0.99 * stored)
      fmt::print(stderr, "hopper render: note: positions are stored every {:g} time units, so about {:.0f} movie frames "
                 "show each stored frame (lower --frames-per-time or store more: output.trajectory_every)\n",
                 stored, stored * m.frames_per_time);
  }
  const bool tty = !a.quiet && isatty(fileno(stderr));
  const auto rep = render::render_movie(run, m, [&](std::int64_t done, std::int64_t total) {
    if (tty && (done % 25 == 0 || done == total)) fmt::print(stderr, "\rframe {} / {}", done, total);
  });
  if (tty) fmt::print(stderr, "\n");
  if (!a.quiet) {
    fmt::print(
        "hopper render: wrote {} ({} frames, t = {:g} .. {:g}, {:.1f} s at {} fps)\n"
        "  {:.1f} frames/s rendered+encoded ({:.1f} s: setup {:.1f} s, read {:.1f} s, live analysis {:.1f} s, "
        "draw {:.1f} s, waiting for the encoder {:.1f} s; {:.1f} ms CPU per frame, all threads)\n"
        "  disk colours: {} collisions per unit time; renderer {}\n",
        a.output, rep.frames, rep.t0, rep.t1, rep.frames / double(m.fps), m.fps, rep.frames_per_second,
        rep.wall_seconds, rep.setup_seconds, rep.read_seconds, rep.live_seconds, rep.draw_seconds, rep.queue_seconds,
        1e3 * rep.cpu_seconds / rep.frames, render::describe(rep.colors.disks), rep.renderer);
    for (const auto& f : rep.colors.fields)
      fmt::print("  {} colours: {}{}\n", f.field->name, render::describe(f.scale), f.diverging ? " (diverging)" : "");
    if (!rep.table_csv.empty())
      fmt::print("  panel table: {}, {}\n", rep.table_csv.string(), rep.table_json.string());
  }
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  auto& m = args->movie;
  CLI::App* cmd = app.add_subcommand("render", "Render a run file as a movie (MP4) or, with --frame, one PNG");
  cmd->add_option("runs", args->runs, "Run file (.h5); several: a comparison movie of them side by side")->required();
  cmd->add_option("-o,--output", args->output, "Output: .mp4 movie, PNG directory (--codec png), or .png with --frame")
      ->required();
  cmd->add_flag("--force", args->force, "Replace an existing output (movie and its panel table, PNG, or frames)");
  cmd->add_option("--frame", args->frame, "Render only the frame nearest this simulation time, as PNG");
  cmd->add_option("--size", args->size, "Frame size WIDTHxHEIGHT in pixels (rounded up to even)")->capture_default_str();
  cmd->add_option("--fps", m.fps, "Movie frames per second of playback")->capture_default_str();
  cmd->add_option("--frames-per-time", m.frames_per_time, "Movie frames per unit of simulation time")
      ->capture_default_str();
  cmd->add_option("--t0", args->t0, "First simulation time (default: first stored positions)");
  cmd->add_option("--t1", args->t1, "Last simulation time (default: last stored positions)");
  cmd->add_option("--layout", args->layout,
                  "dashboard (hopper, field maps, live plots) or single (the hopper with its disks only)")
      ->capture_default_str();
  cmd->add_option("--fields", args->fields,
                  "Field-map panels of the dashboard, comma-separated: vx, vy, phi, sxx, sxy, syx, syy, count, ncoll")
      ->capture_default_str();
  cmd->add_option("--overlay", m.overlay, "Isolines of this field drawn over the disks");
  cmd->add_option("--colormap", m.colormap, "Disk colormap: viridis, magma, inferno, plasma, cividis")
      ->capture_default_str();
  cmd->add_option("--color-scale", args->color_scale,
                  "Disk colour scale: auto (log when the run's frequencies span more than a decade), linear or log")
      ->capture_default_str();
  cmd->add_option("--color-range", args->color_range,
                  "Disk colour range in collisions per unit time: auto (the run's 2nd-98th percentile of disks away "
                  "from the side walls) or LO,HI")
      ->capture_default_str();
  cmd->add_option("--collision-window", m.collision_window,
                  "Time over which disk collisions are counted, centred on each frame")
      ->capture_default_str();
  cmd->add_option("--field-window,--overlay-window", m.field_window,
                  "Running-mean length of the fields (simulation time)")
      ->capture_default_str();
  cmd->add_option("--field-range", args->field_ranges,
                  "Fixed colour range of a field, NAME=LO,HI (repeatable; default: the run's rule)");
  cmd->add_flag("--chains", args->chains, "Draw chains of frequently colliding disks (default: if pairs are stored)");
  cmd->add_flag("--no-chains", args->no_chains, "Do not draw chains");
  cmd->add_option("--top-fraction", m.top_fraction, "Chains: fraction of disks with the most collisions")
      ->capture_default_str();
  cmd->add_option("--live-every", m.live_every,
                  "Live plot panels: recompute the accumulated analysis every this much simulation time")
      ->capture_default_str();
  cmd->add_option("--discard", args->discard,
                  "Live plot panels: transient dropped before the analysis (default: the scene's analysis.discard)");
  cmd->add_flag("--no-panel-table", args->no_table, "Do not write <movie>.panels.csv/.json beside the movie");
  cmd->add_option("--codec", args->codec, "h264, mpeg4 or png (a directory of PNG frames)")->capture_default_str();
  cmd->add_option("--crf", m.crf, "Quality: x264 CRF (lower is better; mpeg4 uses q = crf/6)")->capture_default_str();
  cmd->add_option("--preset", m.preset, "x264 preset")->capture_default_str();
  cmd->add_option("--threads", m.threads, "Encoder threads (0: automatic)")->capture_default_str();
  cmd->add_option("--msaa", m.samples, "Multisample antialiasing samples (1: shader antialiasing only)")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "No progress or summary");
  cmd->callback([args] { run_render(*args); });
}

}  // namespace hopperflow::app
