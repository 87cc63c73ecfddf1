#include "render/movie/live_analysis.h"

#include <algorithm>
#include <cmath>

#include "analysis/correlation.h"
#include "analysis/measure.h"
#include "analysis/region.h"

namespace hopperflow::render {

namespace {
using analysis::Quantity;
constexpr Quantity kLive[3] = {Quantity::vy, Quantity::syy, Quantity::sxy};
}  // namespace

LiveAnalysis::LiveAnalysis(const io::RunReader& run, const analysis::AnalysisOptions& opt) : run_(run), opt_(opt) {
  const SceneDesc& scene = run.scene();
  tau_ = run.tau();
  const auto& times = run.frame_times();
  const std::int64_t n = run.frame_count();
  t_discard_ = opt.discard.value_or(scene.discard);
  f0_ = std::lower_bound(times.begin(), times.begin() + n, t_discard_ - 1e-6 * tau_) - times.begin();
  total_ = std::max<std::int64_t>(0, n - f0_);
  // The region exactly as analyze_run chooses it.
  double y0 = opt.region_y0.value_or(scene.region_y0), y1 = opt.region_y1.value_or(scene.region_y1);
  if (opt.region_from_top0 && opt.region_from_top1)
    y0 = scene.height - *opt.region_from_top1, y1 = scene.height - *opt.region_from_top0;
  region_ = analysis::make_region(run.grid(), y0, y1, opt.wall_margin.value_or(scene.wall_margin), run.path().string());
  const FieldGrid& grid = run.grid();
  const std::size_t cells = grid.size();
  // v_y over the whole run (the flow-speed series starts at t = 0), the others after the discard.
  std::vector<double> vflow_frame(static_cast<std::size_t>(n), 0.0);
  for (int q = 0; q < 3; ++q) {
    const auto field = run.read_field(analysis::name(kLive[q]), 0, n);
    series_q_[q].resize(total_, region_.boxes());
    for (std::int64_t f = 0; f < n; ++f) {
      int b = 0;
      double sum = 0;
      for (int iy = region_.iy0; iy <= region_.iy1; ++iy)
        for (int ix = region_.ix0; ix <= region_.ix1; ++ix, ++b) {
          const double v = field[f * cells + grid.index(ix, iy)];
          if (f >= f0_) series_q_[q](f - f0_, b) = v;
          sum += v;
        }
      if (q == 0) vflow_frame[f] = -sum / region_.boxes();
    }
  }
  exits_ = run.read_series("exits");
  vflow_cum_.assign(static_cast<std::size_t>(total_ + 1), 0.0);
  for (std::int64_t u = 0; u < total_; ++u) vflow_cum_[u + 1] = vflow_cum_[u] + vflow_frame[f0_ + u];
  // Trailing means over `smooth` time units, sampled at most ~2000 times.
  series_.smooth = std::max(5.0, tau_);  // exits come one at a time: a shorter mean is mostly counting noise
  const std::int64_t w = std::max<std::int64_t>(1, std::llround(series_.smooth / tau_));
  const std::int64_t step = std::max<std::int64_t>(1, n / 2000);
  double acc = 0;
  std::vector<double> cum(static_cast<std::size_t>(n + 1), 0.0);
  for (std::int64_t f = 0; f < n; ++f) cum[f + 1] = (acc += vflow_frame[f]);
  for (std::int64_t f = 0; f < n; f += step) {
    const std::int64_t a = std::max<std::int64_t>(0, f + 1 - w);
    const double span = static_cast<double>(f + 1 - a) * tau_;
    series_.t.push_back(times[f] + tau_);
    series_.v_flow.push_back((cum[f + 1] - cum[a]) / static_cast<double>(f + 1 - a));
    const double e1 = f < static_cast<std::int64_t>(exits_.size()) ? exits_[f] : 0;
    const double e0 = a > 0 && a - 1 < static_cast<std::int64_t>(exits_.size()) ? exits_[a - 1] : 0;
    series_.outflow.push_back((e1 - e0) / span);
  }
}

std::int64_t LiveAnalysis::used_at(double t) const {
  const auto& times = run_.frame_times();
  // Frames f0.. whose window [time, time + tau] ends by t.
  const auto end = std::upper_bound(times.begin() + f0_, times.begin() + f0_ + total_, t - tau_ + 1e-9 * tau_);
  return end - (times.begin() + f0_);
}

double LiveAnalysis::v_flow_mean(double t) const {
  const std::int64_t used = used_at(t);
  return used > 0 ? vflow_cum_[used] / static_cast<double>(used) : std::nan("");
}

double LiveAnalysis::max_lag_time() const {
  int max_lag = std::max(1, static_cast<int>(std::lround(opt_.max_lag / tau_)));
  if (opt_.max_lag_auto) max_lag = std::max<std::int64_t>(1, std::min<std::int64_t>(max_lag, total_ / opt_.blocks / 2));
  return max_lag * tau_;
}

double LiveAnalysis::max_separation() const { return (region_.rows() - 1) * run_.grid().box; }

LiveState LiveAnalysis::compute(std::int64_t used) const {
  LiveState s;
  used = std::clamp<std::int64_t>(used, 0, total_);
  s.frames = used;
  const auto& times = run_.frame_times();
  s.t_begin = f0_ < run_.frame_count() ? times[f0_] : t_discard_;
  s.t_end = used > 0 ? times[f0_ + used - 1] + tau_ : s.t_begin;
  // The checks of analyze_run: every block spans at least twice the max lag.
  int max_lag = std::max(1, static_cast<int>(std::lround(opt_.max_lag / tau_)));
  if (opt_.max_lag_auto) max_lag = std::max<std::int64_t>(1, std::min<std::int64_t>(max_lag, used / opt_.blocks / 2));
  if (opt_.blocks < 2 || used < static_cast<std::int64_t>(opt_.blocks) * 2 * max_lag) return s;
  s.ready = true;
  const auto blocks = analysis::time_blocks(used, opt_.blocks);
  const auto samples = analysis::bootstrap_samples(opt_.blocks, opt_.bootstrap, opt_.bootstrap_seed);

  const Eigen::MatrixXd& vy = series_q_[0];
  std::vector<double> v_blocks;
  for (auto [b, e] : blocks) v_blocks.push_back(-vy.middleRows(b, e - b).mean());
  using analysis::block_value;
  s.v_flow = block_value(-vy.topRows(used).mean(), v_blocks);
  auto exits_before = [&](std::int64_t u) { return f0_ + u > 0 ? exits_[f0_ + u - 1] : 0.0; };
  std::vector<double> flux_blocks;
  for (auto [b, e] : blocks) flux_blocks.push_back((exits_before(e) - exits_before(b)) / ((e - b) * tau_));
  s.flux = block_value((exits_before(used) - exits_before(0)) / (used * tau_), flux_blocks);

  for (int q = 0; q < 3; ++q) {
    Eigen::MatrixXd X = series_q_[q].topRows(used);
    X.rowwise() -= X.colwise().mean();
    if (kLive[q] == Quantity::sxy) {
      s.sxy = analysis::measure_autocorrelation(kLive[q], X, blocks, max_lag, tau_, samples);
    } else {
      const auto gram = analysis::block_gram(X, blocks);
      auto sc = analysis::measure_spatial(kLive[q], analysis::Axis::y, gram, region_.columns(), region_.rows(),
                                          run_.grid().box, opt_.beta, samples, opt_.spatial_norm);
      (kLive[q] == Quantity::vy ? s.vy : s.syy) = std::move(sc);
    }
  }
  return s;
}

const LiveState& LiveAnalysis::at(double t) {
  const std::int64_t used = used_at(t);
  if (used != cached_used_) {
    cached_ = compute(used);
    cached_used_ = used;
  }
  return cached_;
}

}  // namespace hopperflow::render
