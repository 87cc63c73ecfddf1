// analyze_run: the thin layer that streams a run through io::RunReader into
// the array algorithms of correlation.h, fit.h and chains.h.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "analysis/chains.h"
#include "analysis/correlation.h"
#include "analysis/field_stats.h"
#include "analysis/measure.h"
#include "analysis/region.h"
#include "analysis/results.h"
#include "core/error.h"
#include "io/run_reader.h"

namespace hopperflow::analysis {
namespace {

using Blocks = std::vector<std::pair<Eigen::Index, Eigen::Index>>;

// Region series of the five correlation quantities plus the full-grid maps,
// filled chunk by chunk.
struct StreamedFields {
  std::array<Eigen::MatrixXd, 5> series;  // [quantity] frames x region boxes
  FieldMaps maps;
  std::vector<FieldMaps> block_maps;  // per time block (momentum-balance errors)
};

StreamedFields stream_fields(const io::RunReader& run, const Region& region, std::int64_t f0, std::int64_t used,
                             const Blocks& blocks, std::int64_t chunk) {
  const FieldGrid& grid = run.grid();
  const std::size_t cells = grid.size();
  StreamedFields out;
  for (auto& s : out.series) s.resize(used, region.boxes());
  std::vector<int> block_of(used);
  for (std::size_t b = 0; b < blocks.size(); ++b)
    for (auto u = blocks[b].first; u < blocks[b].second; ++u) block_of[u] = static_cast<int>(b);

  FieldAccumulator all(grid);
  std::vector<FieldAccumulator> per_block(blocks.size(), FieldAccumulator(grid));
  for (std::int64_t start = 0; start < used; start += chunk) {
    const std::int64_t n = std::min(chunk, used - start);
    FieldChunk c;
    c.frames = n;
    for (std::size_t k = 0; k < std::size(kFieldNames); ++k) c.data[k] = run.read_field(kFieldNames[k], f0 + start, n);
    for (std::int64_t t = 0; t < n; ++t) {
      all.add(c, t);
      per_block[block_of[start + t]].add(c, t);
      for (std::size_t q = 0; q < kQuantities.size(); ++q) {
        const auto& f = c.data[field_index(kQuantities[q])];
        int b = 0;
        for (int iy = region.iy0; iy <= region.iy1; ++iy)
          for (int ix = region.ix0; ix <= region.ix1; ++ix)
            out.series[q](start + t, b++) = f[t * cells + grid.index(ix, iy)];
      }
    }
  }
  out.maps = all.maps();
  for (auto& a : per_block) out.block_maps.push_back(a.maps());
  return out;
}

ChainStats chain_stats(const io::RunReader& run, std::int64_t f0, std::int64_t f_end, const AnalysisOptions& opt) {
  const auto& traj = run.trajectory_frames();
  const auto stress = run.read_system_stress();
  const auto& times = run.frame_times();
  ChainAccumulator acc(static_cast<std::size_t>(run.particle_count()), opt.top_fraction);
  std::int64_t windows = 0;
  for (std::int64_t f = f0; f < f_end && windows < opt.chain_windows; ++f) {
    if (!run.has_pairs(f)) continue;
    ++windows;
    const auto w = find_chains(run.read_collisions(f), run.read_pairs(f), opt.top_fraction, run.radius());
    std::vector<Vec2> positions;
    if (std::binary_search(traj.begin(), traj.end(), f)) positions = run.read_positions(f);
    acc.add(w, times[f], positions, &stress[4 * f]);
  }
  return acc.finish();
}

// The time a disk last reached the outlet (exit or reflection: with
// hopper.reflect_probability = 1 none ever exits) if none did for at least
// `quiet` before the end of the run (`at_outlet`: cumulative count at the end
// of each window), or if the run was stopped for clogging (run.stop_when_clogged);
// NaN if disks kept arriving or the container has no outlet.
double clog_time(const SceneDesc& scene, const io::RunStatus& status, const std::vector<double>& at_outlet,
                 const std::vector<double>& times, double tau, double quiet) {
  if (!scene.has_outlet() || at_outlet.empty() || times.size() < at_outlet.size()) return kNaN;
  double last = times.front();
  for (std::size_t k = at_outlet.size(); k-- > 0;)
    if (at_outlet[k] > (k > 0 ? at_outlet[k - 1] : 0.0)) {
      last = times[k] + tau;
      break;
    }
  const double end = times[at_outlet.size() - 1] + tau;
  return status.clogged() || end - last >= quiet ? last : kNaN;
}

}  // namespace

RunAnalysis analyze_run(const io::RunReader& run, const AnalysisOptions& opt) {
  const SceneDesc& scene = run.scene();
  const std::string file = run.path().string();
  RunAnalysis out;
  out.path = file;
  out.scene_name = scene.name;
  out.opening = scene.opening;
  out.funnel_angle = scene.funnel_angle;
  out.seed = scene.seed;
  out.tau = run.tau();

  std::int64_t nframes = run.frame_count();
  std::vector<double> times = run.frame_times();
  if (nframes <= 0 || times.empty()) throw Error(fmt::format("{}: the run holds no complete frames", file));
  const double discard = opt.discard.value_or(scene.discard);
  out.discard = discard;
  auto exits = run.read_series("exits");
  std::vector<double> at_outlet = run.read_series("reflections");
  io::RunStatus status = run.status();
  if (opt.until) {
    // Only the frames whose windows end by `until`: the run as if it had ended there.
    const auto last = std::upper_bound(times.begin(), times.end(), *opt.until - out.tau * (1 - 1e-6));
    const auto keep = static_cast<std::int64_t>(last - times.begin());
    if (keep <= 0)
      throw Error(fmt::format("{}: --until {:g} ends before the first frame's window (t = {:g} + {:g})", file,
                              *opt.until, times.front(), out.tau));
    if (keep < nframes) {
      nframes = keep;
      times.resize(static_cast<std::size_t>(keep));
      status.stop_reason.clear();  // the run went on past `until`: not stopped there
    }
  }
  exits.resize(std::min(exits.size(), times.size()));
  at_outlet.resize(std::min(at_outlet.size(), times.size()));
  const double t_end = times.back() + out.tau;
  for (std::size_t k = 0; k < at_outlet.size() && k < exits.size(); ++k) at_outlet[k] += exits[k];
  out.clogged_at = clog_time(scene, status, at_outlet, times, out.tau, opt.clog_time);
  out.t_end = t_end;
  // A run that clogged, and was stopped for it, before enough frames were
  // left to analyse: no numbers, but not an error (a sweep leaves it out).
  auto too_short = [&](std::string why) {
    if (!out.clogged()) throw Error(why);
    const std::string note = fmt::format("clogged at t = {:.4g}, before enough frames to analyse", out.clogged_at);
    out.v_flow = out.flux = {kNaN, kNaN, note};
    out.t_begin = t_end;
    // Maps of the right size, all "not available", so every reader can index them.
    out.fields.grid = run.grid();
    for (auto* v : {&out.fields.count, &out.fields.vx, &out.fields.vy, &out.fields.sxx, &out.fields.sxy,
                    &out.fields.syx, &out.fields.syy, &out.fields.phi, &out.fields.ncoll})
      v->assign(out.fields.grid.size(), kNaN);
    return out;
  };
  const auto f0 =
      static_cast<std::int64_t>(std::lower_bound(times.begin(), times.end(), discard - 1e-6 * out.tau) - times.begin());
  if (f0 >= nframes)
    return too_short(
        fmt::format("{}: the run covers t = {:g}..{:g} ({} frames), but the first {:g} time units are "
                    "discarded as transient{}",
                    file, times.front(), t_end, nframes, discard,
                    opt.discard ? "" : " (the scene's analysis.discard); pass a smaller --discard"));
  const std::int64_t used = nframes - f0;
  if (opt.blocks < 2) throw Error(fmt::format("{}: --blocks must be at least 2 (got {})", file, opt.blocks));
  int max_lag = std::max(1, static_cast<int>(std::lround(opt.max_lag / out.tau)));
  if (opt.max_lag_auto) max_lag = std::max<std::int64_t>(1, std::min<std::int64_t>(max_lag, used / opt.blocks / 2));
  const std::int64_t need = static_cast<std::int64_t>(opt.blocks) * 2 * max_lag;
  if (used < need)
    return too_short(
        fmt::format("{}: {} frames ({:g} time units) remain after discarding {:g}, but a max lag of {:g} "
                    "with {} blocks needs at least {} frames ({:g} time units: every block must span twice "
                    "the max lag); lower --max-lag, --blocks or --discard",
                    file, used, used * out.tau, discard, max_lag * out.tau, opt.blocks, need, need * out.tau));

  double y0 = opt.region_y0.value_or(scene.region_y0), y1 = opt.region_y1.value_or(scene.region_y1);
  const bool from_top = opt.region_from_top0 && opt.region_from_top1;
  if (from_top) y0 = scene.height - *opt.region_from_top1, y1 = scene.height - *opt.region_from_top0;
  out.region = make_region(run.grid(), y0, y1, opt.wall_margin.value_or(scene.wall_margin), file);
  out.region.from_top = from_top;
  out.t_begin = times[f0];
  out.t_end = t_end;
  out.frames = used;

  const Blocks blocks = time_blocks(used, opt.blocks);
  StreamedFields sf = stream_fields(run, out.region, f0, used, blocks, std::max<std::int64_t>(1, opt.chunk_frames));
  out.fields = std::move(sf.maps);

  // v_flow: box mean over region boxes (each box weighted equally), sign flipped so downward flow is > 0.
  const auto& vy = sf.series[static_cast<int>(Quantity::vy)];
  std::vector<double> v_blocks;
  for (auto [b, e] : blocks) v_blocks.push_back(-vy.middleRows(b, e - b).mean());
  out.v_flow = block_value(-vy.mean(), v_blocks);

  // Outlet flux from the cumulative exit count at the end of each window.
  auto exits_before = [&](std::int64_t u) { return f0 + u > 0 ? exits[f0 + u - 1] : 0.0; };
  std::vector<double> flux_blocks;
  for (auto [b, e] : blocks) flux_blocks.push_back((exits_before(e) - exits_before(b)) / ((e - b) * out.tau));
  out.flux = block_value((exits_before(used) - exits_before(0)) / (used * out.tau), flux_blocks);

  // Momentum balance from the time-averaged maps, errors from the block maps.
  double mass = 0, area = 0, wall_reach = 0;
  for (double r : run.radius()) {
    wall_reach = std::max(wall_reach, 2 * r);
    mass += disk_mass(scene, 2 * r);
    area += M_PI * r * r;
  }
  const double mass_per_area = area > 0 ? mass / area : kNaN;
  const double g = norm(scene.gravity);
  out.momentum = momentum_balance(out.fields, out.region, mass_per_area, g, wall_reach);
  {
    std::vector<double> dxy, dyx, dyy, w;
    for (const auto& m : sf.block_maps) {
      const auto mb = momentum_balance(m, out.region, mass_per_area, g, wall_reach);
      dxy.push_back(mb.dx_sxy.value);
      dyx.push_back(mb.dx_syx.value);
      dyy.push_back(mb.dy_syy.value);
      w.push_back(mb.weight_density.value);
    }
    out.momentum.dx_sxy = block_value(out.momentum.dx_sxy.value, dxy);
    out.momentum.dx_syx = block_value(out.momentum.dx_syx.value, dyx);
    out.momentum.dy_syy = block_value(out.momentum.dy_syy.value, dyy);
    out.momentum.weight_density = block_value(out.momentum.weight_density.value, w);
  }

  // Correlations of the fluctuations about each box's time mean.
  const auto samples = bootstrap_samples(opt.blocks, opt.bootstrap, opt.bootstrap_seed);
  std::vector<SpatialCorrelation> along_y, along_x;
  for (std::size_t q = 0; q < kQuantities.size(); ++q) {
    Eigen::MatrixXd& X = sf.series[q];
    X.rowwise() -= X.colwise().mean();
    out.autocorrelation.push_back(measure_autocorrelation(kQuantities[q], X, blocks, max_lag, out.tau, samples));
    const auto gram = block_gram(X, blocks);
    along_y.push_back(measure_spatial(kQuantities[q], Axis::y, gram, out.region.columns(), out.region.rows(),
                                      run.grid().box, opt.beta, samples, opt.spatial_norm));
    along_x.push_back(measure_spatial(kQuantities[q], Axis::x, gram, out.region.columns(), out.region.rows(),
                                      run.grid().box, opt.beta, samples, opt.spatial_norm));
    X.resize(0, 0);  // release the series as soon as it is used
  }
  out.spatial = std::move(along_y);
  out.spatial.insert(out.spatial.end(), along_x.begin(), along_x.end());

  out.chains = chain_stats(run, f0, nframes, opt);
  return out;
}

}  // namespace hopperflow::analysis
