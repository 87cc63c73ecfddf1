#include "render/movie/movie.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fmt/core.h>
#include <limits>
#include <memory>

#include "core/error.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/movie/dashboard.h"
#include "render/movie/live_analysis.h"
#include "render/movie/movie_data.h"
#include "render/movie/panel_table.h"

namespace hopperflow::render {

namespace {

int even(int v) { return v + (v & 1); }

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// A round upper limit for a plot axis: the next 1-2-5 step above v.
double round_up(double v) {
  if (!(v > 0)) return 1;
  const double mag = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0})
    if (m * mag >= v) return m * mag;
  return 10 * mag;
}

// Everything a movie or snapshot needs before its first frame.
struct Setup {
  MovieOptions opt;
  std::unique_ptr<MovieData> data;
  RunColors colors;
  std::unique_ptr<LiveAnalysis> live;
  DashboardConfig config;
  std::vector<std::size_t> map_fields;  // MovieData field index of each field-map panel
  std::optional<std::size_t> overlay;   // MovieData field index of the isolines
  bool chains = false;
  double t0 = 0, t1 = 0, run_end = 0;
};

std::unique_ptr<Setup> prepare(const io::RunReader& run, const MovieOptions& options, double t0_in, double t1_in) {
  auto s = std::make_unique<Setup>();
  MovieOptions& opt = s->opt;
  opt = options;
  opt.width = even(opt.width);
  opt.height = even(opt.height);
  if (opt.width < 64 || opt.height < 64) throw Error(fmt::format("--size {}x{} is too small", opt.width, opt.height));
  if (!(opt.frames_per_time > 0)) throw Error(fmt::format("--frames-per-time {} must be positive", opt.frames_per_time));
  if (!(opt.top_fraction > 0 && opt.top_fraction <= 1))
    throw Error(fmt::format("--top-fraction {} is not in (0, 1]", opt.top_fraction));
  colormap(opt.colormap);  // unknown names fail before any work
  const bool dashboard = opt.layout == MovieLayout::Dashboard;
  std::vector<std::string> names;
  if (dashboard) names = opt.fields;
  for (const auto& n : names)
    if (!find_field(n)) throw Error(fmt::format("unknown field '{}' (fields: {})", n, field_name_list()));
  if (!opt.overlay.empty()) {
    if (!find_field(opt.overlay))
      throw Error(fmt::format("unknown overlay field '{}' (fields: {})", opt.overlay, field_name_list()));
    auto it = std::find(names.begin(), names.end(), opt.overlay);
    s->overlay = it - names.begin();
    if (it == names.end()) names.push_back(opt.overlay);
  }
  for (std::size_t k = 0; dashboard && k < opt.fields.size(); ++k) s->map_fields.push_back(k);

  // Chains by default whenever the run stored pair counts.
  const auto& traj = run.trajectory_frames();
  bool pairs = false;
  for (std::int64_t f : traj) pairs = pairs || run.has_pairs(f);
  s->chains = opt.chains.value_or(pairs);
  s->data = std::make_unique<MovieData>(run, MovieDataOptions{.collision_window = opt.collision_window,
                                                              .fields = names,
                                                              .field_window = opt.field_window,
                                                              .chains = s->chains,
                                                              .top_fraction = opt.top_fraction});
  const MovieData& data = *s->data;
  const double first = data.first_time(), last = data.last_time(), tau = run.tau();
  if (!(t1_in >= t0_in) || t1_in < first - tau || t0_in > last + tau)
    throw Error(fmt::format("{}: empty time range [{:g}, {:g}]: stored positions cover [{:g}, {:g}]",
                            run.path().string(), t0_in, t1_in, first, last));
  s->t0 = std::max(t0_in, first);
  s->t1 = std::min(t1_in, last);
  s->run_end = run.frame_times().back() + tau;

  s->colors = run_colors(data, {.disk_colormap = opt.colormap,
                                .disk_scale = opt.color_scale,
                                .disk_range = opt.color_range,
                                .field_range = opt.field_range});

  DashboardConfig& cfg = s->config;
  const SceneDesc& scene = run.scene();
  cfg.spec.width = opt.width;
  cfg.spec.height = opt.height;
  cfg.spec.title = fmt::format("{} — {} disks, opening A = {:g} d{}", scene.name, run.particle_count(), scene.opening,
                               scene.funnel_angle > 0 ? fmt::format(", funnel {:g}°", scene.funnel_angle) : "");
  cfg.spec.time_sample = fmt::format("t = {:.2f}  √(d/g)", -std::max(std::abs(first), std::abs(s->run_end)) * 1.0001);
  HopperPanelSpec disks;
  const double cw = static_cast<double>(std::max<std::int64_t>(1, std::llround(opt.collision_window / tau))) * tau;
  disks.title = fmt::format("collision frequency, over Δt = {:g}", cw);
  disks.bar = {.scale = s->colors.disks, .band_edges = {}, .label = "f_{coll}  (1/√(d/g))"};
  if (s->chains) {
    disks.chain_legend = true;
    disks.caption = fmt::format("chains: links among the {:g} % most colliding disks", 100 * opt.top_fraction);
  }
  HopperViewStyle dstyle{.disks = s->colors.disks, .chains = s->chains, .chain_max_weight = s->colors.chain_max_weight};
  if (s->overlay) {
    const FieldColors& fc = s->colors.fields[*s->overlay];
    dstyle.field = FieldDraw::Isolines;
    dstyle.field_scale = fc.scale;
    dstyle.field_levels = fc.scale.band_edges(8);
    const double step = dstyle.field_levels.size() > 2 ? dstyle.field_levels[2] - dstyle.field_levels[1] : 0;
    disks.caption += fmt::format("{}isolines: {} every {:g} {}", disks.caption.empty() ? "" : "; ", fc.field->label,
                                 step, fc.field->unit);
  }
  cfg.spec.hoppers.push_back(disks);
  cfg.views.push_back(dstyle);
  for (std::size_t k : s->map_fields) {
    const FieldColors& fc = s->colors.fields[k];
    HopperViewStyle fs;
    fs.field = FieldDraw::Map;
    fs.field_scale = fc.scale;
    fs.field_levels = fc.scale.band_edges(12);
    HopperPanelSpec p;
    p.title = fmt::format("{}, mean over Δt = {:g}", fc.field->label, std::max(opt.field_window, tau));
    p.caption = fmt::format("{}; grey: no disk", fc.field->description);
    p.bar = {.scale = fc.scale, .band_edges = fs.field_levels, .label = labelled(*fc.field)};
    cfg.spec.hoppers.push_back(p);
    cfg.views.push_back(fs);
  }
  cfg.spec.plots = 0;
  if (dashboard) {
    s->live = std::make_unique<LiveAnalysis>(run, opt.analysis);
    const LiveAnalysis& live = *s->live;
    cfg.spec.plots = 4;
    cfg.max_separation = std::max(1.0, live.max_separation());
    cfg.max_lag = live.max_lag_time();
    const TimeSeries& ts = live.series();
    cfg.t_first = run.frame_times().front();
    cfg.t_last = s->run_end;
    double qmax = 0, vmax = 0;
    for (double v : ts.outflow) qmax = std::max(qmax, v);
    for (double v : ts.v_flow) vmax = std::max(vmax, v);
    cfg.outflow_max = round_up(1.05 * qmax);
    cfg.v_flow_max = round_up(1.05 * vmax);
    cfg.discard = live.discard_time();
    cfg.beta = opt.analysis.beta;
  }
  return s;
}

struct FrameData {
  std::vector<Vec2> position;
  std::vector<double> value;
  std::vector<ChainLink> chains;
  std::vector<std::vector<double>> fields;
  std::vector<double> overlay;
};

DashboardFrame assemble(const io::RunReader& run, const Setup& s, double t, FrameData& buf) {
  const MovieData& data = *s.data;
  const std::int64_t f = data.frame_at(t);
  buf.position = run.read_positions(f);
  const auto counts = data.collisions(f);
  buf.value = data.frequency(counts, f);
  buf.chains.clear();
  if (s.chains) buf.chains = data.chains(counts, f);
  buf.fields.clear();
  for (std::size_t k : s.map_fields) buf.fields.push_back(data.field_mean(k, t));
  buf.overlay.clear();
  if (s.overlay) buf.overlay = data.field_mean(*s.overlay, t);
  DashboardFrame out;
  out.time = t;
  out.disks = {.time = t, .position = buf.position, .radius = data.radius(), .disk_value = buf.value,
               .grid = &data.grid(), .field = {}, .chains = buf.chains};
  out.fields = buf.fields;
  out.overlay = buf.overlay;
  return out;
}

// The time up to which the live panels accumulate at movie time t: a grid of
// `every` from the discard (at most 200 updates), and the end of the run on a
// last frame that shows the last stored positions.
double live_time(const Setup& s, double t, bool last_frame) {
  if (last_frame && t >= s.data->last_time() - 1e-9) return s.run_end;
  const double d = s.live->discard_time();
  if (t <= d) return t;
  const double every = std::max({s.opt.live_every, (s.run_end - d) / 200, 1e-9});
  return d + std::floor((t - d) / every + 1e-9) * every;
}

double series_at(const TimeSeries& ts, const std::vector<double>& v, double t) {
  auto it = std::upper_bound(ts.t.begin(), ts.t.end(), t + 1e-9);
  if (it == ts.t.begin()) return std::nan("");
  return v[(it - ts.t.begin()) - 1];
}

PanelRow table_row(const Setup& s, double t, double shown, const LiveState* live) {
  PanelRow r;
  r.time = t;
  r.shown_time = shown;
  if (!s.live) return r;
  const TimeSeries& ts = s.live->series();
  r.outflow = series_at(ts, ts.outflow, t);
  r.v_flow_now = series_at(ts, ts.v_flow, t);
  if (live) {
    r.live_t_end = live->t_end;
    r.live_frames = live->frames;
    if (live->ready) {
      r.flux = live->flux;
      r.v_flow = live->v_flow;
      r.lambda_vy = live->vy.fixed_beta.lambda;
      r.lambda_syy = live->syy.fixed_beta.lambda;
      r.tau_sxy = live->sxy.tau_01;
    }
  }
  return r;
}

std::vector<std::pair<std::string, std::string>> option_list(const MovieOptions& o, const Setup& s) {
  std::string fields;
  for (const auto& f : o.fields) fields += (fields.empty() ? "" : ",") + f;
  return {{"size", fmt::format("{}x{}", o.width, o.height)},
          {"layout", o.layout == MovieLayout::Dashboard ? "dashboard" : "single"},
          {"frames_per_time", fmt::format("{:g}", o.frames_per_time)},
          {"fps", std::to_string(o.fps)},
          {"t0", fmt::format("{:g}", s.t0)},
          {"t1", fmt::format("{:g}", s.t1)},
          {"fields", fields},
          {"overlay", o.overlay},
          {"collision_window", fmt::format("{:g}", o.collision_window)},
          {"field_window", fmt::format("{:g}", o.field_window)},
          {"chains", s.chains ? "yes" : "no"},
          {"top_fraction", fmt::format("{:g}", o.top_fraction)},
          {"live_every", fmt::format("{:g}", o.live_every)}};
}

}  // namespace

MovieLayout parse_layout(const std::string& s) {
  if (s == "dashboard") return MovieLayout::Dashboard;
  if (s == "single") return MovieLayout::Single;
  throw Error(fmt::format("--layout '{}' is not dashboard or single", s));
}

std::pair<std::filesystem::path, std::filesystem::path> panel_table_paths(const std::filesystem::path& movie) {
  std::filesystem::path stem = movie;
  if (stem.has_extension()) stem.replace_extension();
  return {stem.string() + ".panels.csv", stem.string() + ".panels.json"};
}

MovieReport render_movie(const io::RunReader& run, const MovieOptions& options,
                         const std::function<void(std::int64_t, std::int64_t)>& progress) {
  using clock = std::chrono::steady_clock;
  auto seconds = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  const auto start = clock::now();
  const double cpu_start = process_cpu_seconds();
  check_writable_parent(options.output);
  const double inf = std::numeric_limits<double>::infinity();
  auto setup = prepare(run, options, options.t0.value_or(-inf), options.t1.value_or(inf));
  Setup& s = *setup;
  const MovieOptions& opt = s.opt;
  const auto n = static_cast<std::int64_t>(std::floor((s.t1 - s.t0) * opt.frames_per_time + 1e-9)) + 1;
  MovieReport rep;
  rep.frames = n;
  rep.t0 = s.t0;
  rep.t1 = s.t1;
  rep.colors = s.colors;
  rep.color_lo = s.colors.disks.lo;
  rep.color_hi = s.colors.disks.hi;

  GlContext gl(opt.width, opt.height, {.samples = opt.samples});
  rep.renderer = gl.renderer();
  Dashboard board(gl, run.scene(), s.config);
  const VideoMetadata meta = {{"title", run.scene().name},
                              {"comment", fmt::format("hopperflow render of {}: t = {} .. {}, {} frames per unit time; "
                                                      "disk colours {}",
                                                      run.path().filename().string(), rep.t0, rep.t1,
                                                      opt.frames_per_time, describe(s.colors.disks))}};
  AsyncVideoEncoder encoder(opt.output,
                            {.width = opt.width, .height = opt.height, .fps = opt.fps, .codec = opt.codec,
                             .crf = opt.crf, .preset = opt.preset, .threads = opt.threads},
                            meta);
  PanelTable table{.scene = run.scene().name, .run = run.path().string(), .colors = s.colors,
                   .collision_window = std::max(opt.collision_window, run.tau()),
                   .field_window = std::max(opt.field_window, run.tau()),
                   .series_smooth = s.live ? s.live->series().smooth : 0,
                   .discard = s.live ? s.live->discard_time() : 0, .beta = opt.analysis.beta,
                   .options = option_list(opt, s), .rows = {}};
  rep.setup_seconds = seconds(start, clock::now());
  FrameData buf;
  for (std::int64_t k = 0; k < n; ++k) {
    const double t = s.t0 + static_cast<double>(k) / opt.frames_per_time;
    const auto t_a = clock::now();
    DashboardFrame f = assemble(run, s, t, buf);
    const auto t_b = clock::now();
    const LiveState* live = nullptr;
    if (s.live) {
      live = &s.live->at(live_time(s, t, k + 1 == n));
      f.live = live;
      f.series = &s.live->series();
    }
    const auto t_c = clock::now();
    Image img = encoder.acquire();
    board.render(f, img);
    const auto t_d = clock::now();
    encoder.add_frame(std::move(img));
    const auto t_e = clock::now();
    table.rows.push_back(table_row(s, t, run.frame_times()[s.data->frame_at(t)], live));
    rep.read_seconds += seconds(t_a, t_b);
    rep.live_seconds += seconds(t_b, t_c);
    rep.draw_seconds += seconds(t_c, t_d);
    rep.queue_seconds += seconds(t_d, t_e);
    if (progress) progress(k + 1, n);
  }
  const auto t_flush = clock::now();
  encoder.finish();
  rep.queue_seconds += seconds(t_flush, clock::now());
  if (opt.panel_table) {
    std::tie(rep.table_csv, rep.table_json) = panel_table_paths(opt.output);
    write_panel_table(table, rep.table_csv, rep.table_json);
  }
  rep.wall_seconds = seconds(start, clock::now());
  rep.cpu_seconds = process_cpu_seconds() - cpu_start;
  rep.frames_per_second = rep.frames / rep.wall_seconds;
  return rep;
}

MovieReport render_snapshot(const io::RunReader& run, double time, const std::filesystem::path& png,
                            const MovieOptions& options) {
  check_writable_parent(png);
  auto setup = prepare(run, options, time, time);
  Setup& s = *setup;
  MovieReport rep;
  rep.frames = 1;
  rep.colors = s.colors;
  rep.color_lo = s.colors.disks.lo;
  rep.color_hi = s.colors.disks.hi;
  GlContext gl(s.opt.width, s.opt.height, {.samples = s.opt.samples});
  rep.renderer = gl.renderer();
  Dashboard board(gl, run.scene(), s.config);
  FrameData buf;
  const double t = s.t0;
  DashboardFrame f = assemble(run, s, t, buf);
  if (s.live) {
    f.live = &s.live->at(live_time(s, t, false));
    f.series = &s.live->series();
  }
  Image img;
  board.render(f, img);
  const std::int64_t frame = s.data->frame_at(t);
  const double shown = run.frame_times()[frame];
  rep.t0 = rep.t1 = shown;
  PngText text{{"scene", run.scene().name},
               {"time", fmt::format("{}", shown)},
               {"requested_time", fmt::format("{}", time)},
               {"frame", std::to_string(frame)},
               {"source", run.path().string()},
               {"Software", "hopperflow"},
               {"disk_colors", describe(s.colors.disks)},
               {"disk_color_window", fmt::format("{:g}", std::max(s.opt.collision_window, run.tau()))}};
  for (const auto& fc : s.colors.fields)
    text[fmt::format("field_colors:{}", fc.field->name)] = describe(fc.scale);
  write_png(png, img, text);
  return rep;
}

}  // namespace hopperflow::render
