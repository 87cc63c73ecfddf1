#pragma once
// Movies and snapshots of a run file (`hopper render`). Reads the run only
// through io::RunReader (render/movie/movie_data.h), fixes the colours of the
// whole run by one rule (render/movie/run_colors.h), accumulates the analysis
// up to each frame's time (render/movie/live_analysis.h) and draws each frame
// as a dashboard (render/movie/dashboard.h); H.264 encoding runs on a second
// thread while the next frame is drawn. Beside the movie it writes what the
// panels showed, frame by frame: <movie>.panels.csv and <movie>.panels.json.
//
// Frames sit on a uniform simulation-time grid t_k = t0 + k / frames_per_time
// (t0..t1 inclusive); each shows the nearest stored trajectory frame. Disks
// are coloured by their collision frequency over `collision_window` centred
// on that frame; field maps show running means over `field_window`.
//
//   io::RunReader run("runs/paper.h5");
//   render::MovieOptions opt;
//   opt.output = "flow.mp4";
//   opt.fields = {"vy", "syy"};                 // field-map panels
//   render::MovieReport rep = render::render_movie(run, opt);
//   render::render_snapshot(run, 612.5, "snap.png", opt);   // same colours, ranges in the PNG's tEXt
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/results.h"
#include "io/run_reader.h"
#include "render/movie/run_colors.h"
#include "render/video_encoder.h"

namespace hopperflow::render {

enum class MovieLayout {
  Dashboard,  // hopper with disks and chains, field maps, live plot panels
  Single,     // the hopper with disks only (isolines of `overlay` on top), its colorbar
};
MovieLayout parse_layout(const std::string& s);  // dashboard | single

struct MovieOptions {
  std::filesystem::path output;
  int width = 1920, height = 1080;                 // rounded up to even
  int fps = 25;                                    // movie frames per second of playback
  double frames_per_time = 10;                     // movie frames per unit of simulation time
  std::optional<double> t0, t1;                    // time range (default: all stored positions)
  MovieLayout layout = MovieLayout::Dashboard;
  std::string colormap = "viridis";                // disks
  ColorScaleKind color_scale = ColorScaleKind::Auto;
  std::optional<std::pair<double, double>> color_range;  // disks; default: the run's rule (run_colors.h)
  double collision_window = 0.5;                   // collisions counted over this time, centred on the frame
  std::vector<std::string> fields = {"vy"};        // field-map panels (dashboard layout)
  std::string overlay;                             // isolines of this field over the disks ("" = none)
  double field_window = 1.0;                       // running-mean length of fields (simulation time)
  std::map<std::string, std::pair<double, double>> field_range;  // fixed ranges by field name
  std::optional<bool> chains;                      // default: drawn when the run stored pair counts
  double top_fraction = 0.1;                       // chains: this fraction of disks with most collisions
  double live_every = 1.0;                         // live panels recomputed every this much time (at most 200 times)
  analysis::AnalysisOptions analysis;              // as for `hopper analyze` (region, discard, fit, bootstrap)
  bool panel_table = true;                         // write <output>.panels.csv/.json beside the movie
  Codec codec = Codec::H264;
  int crf = 20;
  std::string preset = "ultrafast";  // x264 preset: the fastest (docs/movies-and-figures.md, Speed)
  int threads = 0;                                 // x264 threads (0 = auto)
  int samples = 1;                                 // MSAA samples (1: shader AA only)
};

struct MovieReport {
  std::int64_t frames = 0;
  double t0 = 0, t1 = 0;
  double wall_seconds = 0;
  double frames_per_second = 0;  // rendered + encoded frames per wall second
  double read_seconds = 0;       // main thread: reading the run and preparing frame data
  double draw_seconds = 0;       // main thread: GL drawing + read-back
  double live_seconds = 0;       // main thread: the accumulated analysis of the live panels
  double queue_seconds = 0;      // main thread: waiting for the encoder queue (encoder is the bottleneck)
  double cpu_seconds = 0;        // CPU time of the whole process (all threads) while rendering
  double setup_seconds = 0;      // before the first frame: reading the run, colour ranges
  RunColors colors;
  double color_lo = 0, color_hi = 0;  // = colors.disks
  std::filesystem::path table_csv, table_json;
  std::string renderer;          // GL_RENDERER
};

// The panel-table paths beside a movie: flow.mp4 -> flow.panels.csv, flow.panels.json.
std::pair<std::filesystem::path, std::filesystem::path> panel_table_paths(const std::filesystem::path& movie);

// Writes the movie (and its panel table). Throws hopperflow::Error for a
// missing field, an empty time range, an unwritable output, an unknown
// colormap or codec, or an existing panel table (never overwritten
// silently); the outputs are then left untouched.
// `progress(done, total)` is called after every frame if given.
MovieReport render_movie(const io::RunReader& run, const MovieOptions& options,
                         const std::function<void(std::int64_t, std::int64_t)>& progress = {});

// One frame at simulation time `time` (nearest stored trajectory frame) as PNG
// with tEXt "scene", "time", "frame", "source" and the colour ranges
// ("disk_colors", "field_colors:<name>"), the same as every movie of the run.
MovieReport render_snapshot(const io::RunReader& run, double time, const std::filesystem::path& png,
                            const MovieOptions& options);

}  // namespace hopperflow::render
