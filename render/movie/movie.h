#pragma once
// Movies and snapshots of a run file (`hopper render`). Reads the run only
// through io::RunReader and draws each frame with render::HopperView; H.264
// encoding runs on a second thread while the next frame is drawn.
//
// Frames sit on a uniform simulation-time grid t_k = t0 + k / frames_per_time
// (t0..t1 inclusive); each shows the nearest stored trajectory frame. Disks
// are coloured by their collision frequency (collisions per unit time) over
// `collision_window` starting at that frame's window; the colour range is
// fixed for the whole movie (2nd–98th percentile of bulk disks over the rendered frames, or
// given). The overlay is a running mean of the box field over
// `overlay_window` centred on the frame (velocities weighted by the disk
// count of each window; boxes that held no disk are left blank).
//
//   io::RunReader run("runs/paper.h5");
//   render::MovieOptions opt;
//   opt.output = "flow.mp4";
//   opt.overlay = "vy";
//   opt.chains = true;
//   render::MovieReport rep = render::render_movie(run, opt);
//   render::render_snapshot(run, 612.5, "snap.png", opt);   // PNG with scene/time tEXt
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "io/run_reader.h"
#include "render/video_encoder.h"

namespace hopperflow::render {

struct MovieOptions {
  std::filesystem::path output;
  int width = 1920, height = 1080;                 // rounded up to even
  int fps = 25;                                    // movie frames per second of playback
  double frames_per_time = 10;                     // movie frames per unit of simulation time
  std::optional<double> t0, t1;                    // time range (default: all stored positions)
  std::string colormap = "viridis";                // disks
  std::optional<std::pair<double, double>> color_range;  // disks; default auto (2nd–98th percentile of bulk disks)
  double collision_window = 0;                     // time over which collisions are counted; 0 = 1/frames_per_time
  std::string overlay;                             // "" | vx | vy | sxx | sxy | syy | phi
  double overlay_alpha = 0.45;
  double overlay_window = 1.0;                     // running-mean length (simulation time); <= tau: one window
  std::optional<std::pair<double, double>> overlay_range;  // default auto (symmetric for signed fields)
  std::string overlay_colormap;                    // default: coolwarm for signed fields, magma otherwise
  bool chains = false;
  double top_fraction = 0.1;                       // chains: this fraction of disks with most collisions
  Codec codec = Codec::H264;
  int crf = 20;
  std::string preset = "superfast";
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
  double queue_seconds = 0;      // main thread: waiting for the encoder queue (encoder is the bottleneck)
  double cpu_seconds = 0;        // CPU time of the whole process (all threads) while rendering
  double color_lo = 0, color_hi = 0;
  double overlay_lo = 0, overlay_hi = 0;
  std::string renderer;          // GL_RENDERER
};

// Writes the movie. Throws hopperflow::Error for a missing field, an empty
// time range, an unwritable output, an unknown colormap or codec; the output
// is then left untouched (no half-written file under its name).
// `progress(done, total)` is called after every frame if given.
MovieReport render_movie(const io::RunReader& run, const MovieOptions& options,
                         const std::function<void(std::int64_t, std::int64_t)>& progress = {});

// One frame at simulation time `time` (nearest stored trajectory frame) as PNG
// with tEXt "scene", "time", "frame", "source". Returns the report of that frame.
MovieReport render_snapshot(const io::RunReader& run, double time, const std::filesystem::path& png,
                            const MovieOptions& options);

}  // namespace hopperflow::render
