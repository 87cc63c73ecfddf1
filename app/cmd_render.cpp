// `hopper render RUN.h5 -o flow.mp4 [...]` — a movie of a run file, or with
// `--frame T` one frame as PNG. See docs/movies-and-figures.md.
#include <fmt/core.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "app/commands.h"
#include "core/error.h"
#include "io/run_reader.h"
#include "render/movie/movie.h"

namespace hopperflow::app {
namespace {

struct RenderArgs {
  std::string run, output, size = "1920x1080", color_range = "auto", overlay_range = "auto", codec = "h264";
  std::optional<double> frame, t0, t1;
  bool quiet = false;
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

void run_render(RenderArgs& a) {
  auto& m = a.movie;
  std::tie(m.width, m.height) = parse_size(a.size);
  m.color_range = parse_range("--color-range", a.color_range);
  m.overlay_range = parse_range("--overlay-range", a.overlay_range);
  m.codec = render::parse_codec(a.codec);
  m.t0 = a.t0;
  m.t1 = a.t1;
  m.output = a.output;
  const std::string ext = std::filesystem::path(a.output).extension().string();
  if (a.frame && ext != ".png") throw Error(fmt::format("-o {}: --frame writes a PNG; name it *.png", a.output));
  if (!a.frame && ext == ".png")
    throw Error(fmt::format("-o {}: a movie is not a .png; use --frame T for one PNG or --codec png -o DIR for a PNG "
                            "sequence", a.output));
  io::RunReader run(a.run);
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
  if (!a.quiet)
    fmt::print(
        "hopper render: wrote {} ({} frames, t = {:g} .. {:g}, {:.1f} s at {} fps)\n"
        "  {:.1f} frames/s rendered+encoded ({:.1f} s: read {:.1f} s, draw {:.1f} s, waiting for the encoder {:.1f} s; "
        "{:.1f} ms CPU per frame, all threads)\n"
        "  disk colour range {:.4g} .. {:.4g} collisions per unit time{}; renderer {}\n",
        a.output, rep.frames, rep.t0, rep.t1, rep.frames / double(m.fps), m.fps, rep.frames_per_second,
        rep.wall_seconds, rep.read_seconds, rep.draw_seconds, rep.queue_seconds, 1e3 * rep.cpu_seconds / rep.frames,
        rep.color_lo, rep.color_hi,
        m.overlay.empty() ? std::string() : fmt::format(", {} range {:.4g} .. {:.4g}", m.overlay, rep.overlay_lo, rep.overlay_hi),
        rep.renderer);
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  auto& m = args->movie;
  CLI::App* cmd = app.add_subcommand("render", "Render a run file as a movie (MP4) or, with --frame, one PNG");
  cmd->add_option("run", args->run, "Run file (.h5)")->required();
  cmd->add_option("-o,--output", args->output, "Output: .mp4 movie, PNG directory (--codec png), or .png with --frame")
      ->required();
  cmd->add_option("--frame", args->frame, "Render only the frame nearest this simulation time, as PNG");
  cmd->add_option("--size", args->size, "Frame size WIDTHxHEIGHT in pixels (rounded up to even)")->capture_default_str();
  cmd->add_option("--fps", m.fps, "Movie frames per second of playback")->capture_default_str();
  cmd->add_option("--frames-per-time", m.frames_per_time, "Movie frames per unit of simulation time")
      ->capture_default_str();
  cmd->add_option("--t0", args->t0, "First simulation time (default: first stored positions)");
  cmd->add_option("--t1", args->t1, "Last simulation time (default: last stored positions)");
  cmd->add_option("--colormap", m.colormap, "Disk colormap: viridis, magma, inferno, plasma, cividis")
      ->capture_default_str();
  cmd->add_option("--color-range", args->color_range,
                  "Disk colour range in collisions per unit time: auto (2nd-98th percentile of disks away from the side walls) or LO,HI")
      ->capture_default_str();
  cmd->add_option("--collision-window", m.collision_window,
                  "Time over which disk collisions are counted (0: one frame spacing, 1/frames-per-time)")
      ->capture_default_str();
  cmd->add_option("--overlay", m.overlay, "Field overlay: vx, vy, sxx, sxy, syy or phi");
  cmd->add_option("--overlay-alpha", m.overlay_alpha, "Opacity of the filled contours")->capture_default_str();
  cmd->add_option("--overlay-window", m.overlay_window, "Running-mean length of the overlay field (simulation time)")
      ->capture_default_str();
  cmd->add_option("--overlay-range", args->overlay_range,
                  "Overlay colour range: auto (symmetric 98th percentile of |value| for signed fields) or LO,HI")
      ->capture_default_str();
  cmd->add_option("--overlay-colormap", m.overlay_colormap, "Overlay colormap (default coolwarm for signed fields, magma otherwise)");
  cmd->add_flag("--chains", m.chains, "Draw chains of frequently colliding disks");
  cmd->add_option("--top-fraction", m.top_fraction, "Chains: fraction of disks with the most collisions")
      ->capture_default_str();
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
