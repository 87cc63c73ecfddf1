#include "render/movie/comparison.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fmt/core.h>
#include <memory>

#include "core/error.h"
#include "render/gl_context.h"
#include "render/movie/dashboard.h"
#include "render/movie/live_analysis.h"
#include "render/movie/movie_data.h"

namespace hopperflow::render {

namespace {
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
}  // namespace

MovieReport render_comparison(const std::vector<const io::RunReader*>& runs_in, const MovieOptions& options,
                              const std::function<void(std::int64_t, std::int64_t)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  if (runs_in.empty()) throw Error("a comparison movie needs at least one run");
  check_writable_parent(options.output);
  MovieOptions opt = options;
  opt.width += opt.width & 1;
  opt.height += opt.height & 1;
  std::vector<const io::RunReader*> runs = runs_in;
  std::stable_sort(runs.begin(), runs.end(),
                   [](const io::RunReader* a, const io::RunReader* b) { return a->scene().opening < b->scene().opening; });
  std::vector<std::unique_ptr<MovieData>> data;
  std::vector<std::unique_ptr<LiveAnalysis>> live;
  double t0 = -1e300, t1 = 1e300, aspect = 1;
  RunColors shared;
  for (const io::RunReader* r : runs) {
    data.push_back(std::make_unique<MovieData>(*r, MovieDataOptions{.collision_window = opt.collision_window}));
    live.push_back(std::make_unique<LiveAnalysis>(*r, opt.analysis));
    t0 = std::max(t0, data.back()->first_time());
    t1 = std::min(t1, data.back()->last_time());
    aspect = std::max(aspect, r->scene().height / r->scene().width);
    const RunColors c = run_colors(*data.back(), {.disk_colormap = opt.colormap, .disk_scale = opt.color_scale,
                                                  .disk_range = opt.color_range});
    if (data.size() == 1) shared = c;
    shared.disks.lo = std::min(shared.disks.lo, c.disks.lo);
    shared.disks.hi = std::max(shared.disks.hi, c.disks.hi);
    shared.disks.log = shared.disks.log || c.disks.log;
  }
  if (opt.t0) t0 = std::max(t0, *opt.t0);
  if (opt.t1) t1 = std::min(t1, *opt.t1);
  if (!(t1 >= t0)) throw Error(fmt::format("the runs' stored positions share no time (latest start {:g}, earliest end {:g})", t0, t1));

  DashboardConfig cfg;
  cfg.spec.width = opt.width;
  cfg.spec.height = opt.height;
  cfg.spec.title = fmt::format("{} openings side by side (scene {})", runs.size(), runs.front()->scene().name);
  cfg.spec.time_sample = fmt::format("t = {:.2f}  √(d/g)", -std::max(std::abs(t0), std::abs(t1)) * 1.0001);
  cfg.spec.plots = 0;
  const double tau = runs.front()->tau();
  const double cw = static_cast<double>(std::max<std::int64_t>(1, std::llround(opt.collision_window / tau))) * tau;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    HopperPanelSpec p;
    p.title = fmt::format("A = {:g} d", runs[k]->scene().opening);
    p.caption = "v_{flow} = 0.000 √(gd)";
    p.show_bar = k + 1 == runs.size();
    p.bar = {.scale = shared.disks, .band_edges = {}, .label = fmt::format("f_{{coll}} over Δt = {:g}  (1/√(d/g))", cw)};
    cfg.spec.hoppers.push_back(p);
    cfg.views.push_back({.disks = shared.disks});
  }
  SceneDesc scene = runs.front()->scene();
  scene.height = aspect * scene.width;  // the tallest run sets the layout (each hopper keeps its own shape)
  GlContext gl(opt.width, opt.height, {.samples = opt.samples});
  MovieReport rep;
  rep.renderer = gl.renderer();
  rep.colors = shared;
  rep.color_lo = shared.disks.lo, rep.color_hi = shared.disks.hi;
  const auto n = static_cast<std::int64_t>(std::floor((t1 - t0) * opt.frames_per_time + 1e-9)) + 1;
  rep.frames = n, rep.t0 = t0, rep.t1 = t1;
  AsyncVideoEncoder encoder(opt.output,
                            {.width = opt.width, .height = opt.height, .fps = opt.fps, .codec = opt.codec,
                             .crf = opt.crf, .preset = opt.preset, .threads = opt.threads},
                            {{"title", "hopperflow sweep comparison"},
                             {"comment", fmt::format("{} runs, t = {} .. {}, disk colours {}", runs.size(), t0, t1,
                                                     describe(shared.disks))}});
  std::unique_ptr<Dashboard> board;
  std::vector<std::vector<Vec2>> pos(runs.size());
  std::vector<std::vector<double>> freq(runs.size());
  for (std::int64_t k = 0; k < n; ++k) {
    const double t = t0 + static_cast<double>(k) / opt.frames_per_time;
    DashboardConfig c = cfg;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const double v = live[r]->v_flow_mean(t);
      c.spec.hoppers[r].caption = std::isfinite(v) ? fmt::format("v_{{flow}} = {:.3f} √(gd)", v)
                                                   : fmt::format("v_{{flow}} from t = {:g}", live[r]->discard_time());
    }
    // The captions change every frame, the layout does not: one board, captions given per frame.
    if (!board) board = std::make_unique<Dashboard>(gl, scene, c);
    Image img = encoder.acquire();
    board->render_panels(
        t,
        [&](std::size_t r) {
          const std::int64_t f = data[r]->frame_at(t);
          pos[r] = runs[r]->read_positions(f);
          freq[r] = data[r]->frequency(data[r]->collisions(f), f);
          return HopperFrame{.time = t, .position = pos[r], .radius = data[r]->radius(), .disk_value = freq[r]};
        },
        [&](std::size_t r) { return c.spec.hoppers[r].caption; }, img);
    encoder.add_frame(std::move(img));
    if (progress) progress(k + 1, n);
  }
  encoder.finish();
  rep.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rep.cpu_seconds = cpu_seconds() - cpu0;
  rep.frames_per_second = rep.frames / rep.wall_seconds;
  return rep;
}

}  // namespace hopperflow::render
