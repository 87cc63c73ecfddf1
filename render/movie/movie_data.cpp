#include "render/movie/movie_data.h"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "analysis/chains.h"
#include "core/error.h"

namespace hopperflow::render {

MovieData::MovieData(const io::RunReader& run, MovieDataOptions opt) : run_(run), opt_(std::move(opt)) {
  const auto& traj = run.trajectory_frames();
  if (traj.empty()) throw Error(fmt::format("{}: the run has no stored positions", run.path().string()));
  tau_ = run.tau();
  if (!(opt_.collision_window >= 0))
    throw Error(fmt::format("--collision-window {} must not be negative", opt_.collision_window));
  count_windows_ = std::max<std::int64_t>(1, std::llround(opt_.collision_window / tau_));
  radius_ = run.radius();
  for (const std::string& name : opt_.fields) {
    const FieldInfo* f = find_field(name);
    if (!f) throw Error(fmt::format("unknown field '{}' (fields: {})", name, field_name_list()));
    fields_.push_back(f);
  }
  if (opt_.chains) {
    bool any = false;
    for (std::int64_t f : traj) any = any || run.has_pairs(f);
    if (!any)
      throw Error(fmt::format("{}: --chains needs pair counts, but none are stored (output.pairs_every)",
                              run.path().string()));
  }
  if (fields_.empty()) return;
  // Prefix sums over all frames of the run: cum[(f + 1) * nb + i] = sum over frames < f + 1.
  const std::int64_t n = run.frame_count();
  const std::size_t nb = run.grid().size();
  const auto counts = run.read_field("count", 0, n);
  cum_count_.assign(static_cast<std::size_t>(n + 1) * nb, 0.0);
  for (std::int64_t f = 0; f < n; ++f)
    for (std::size_t i = 0; i < nb; ++i) cum_count_[(f + 1) * nb + i] = cum_count_[f * nb + i] + counts[f * nb + i];
  for (const FieldInfo* info : fields_) {
    const auto values = run.read_field(info->name, 0, n);
    auto& cum = cum_value_.emplace_back(static_cast<std::size_t>(n + 1) * nb, 0.0);
    const bool per_disk = info->mean == FieldMean::per_disk;
    for (std::int64_t f = 0; f < n; ++f)
      for (std::size_t i = 0; i < nb; ++i) {
        const double v = values[f * nb + i];
        cum[(f + 1) * nb + i] = cum[f * nb + i] + (per_disk ? counts[f * nb + i] * v : v);
      }
  }
}

double MovieData::first_time() const { return run_.frame_times()[run_.trajectory_frames().front()]; }
double MovieData::last_time() const { return run_.frame_times()[run_.trajectory_frames().back()]; }

std::int64_t MovieData::frame_at(double t) const {
  const auto& traj = run_.trajectory_frames();
  const auto& times = run_.frame_times();
  auto it = std::lower_bound(traj.begin(), traj.end(), t, [&](std::int64_t f, double v) { return times[f] < v; });
  if (it == traj.end()) --it;
  if (it != traj.begin() && std::abs(times[*(it - 1)] - t) <= std::abs(times[*it] - t)) --it;
  return *it;
}

std::pair<std::int64_t, std::int64_t> MovieData::windows(std::int64_t f) const {
  const std::int64_t n = run_.frame_count();
  std::int64_t a = f - count_windows_ / 2, b = a + count_windows_;
  if (a < 0) b = std::min(n, b - a), a = 0;
  if (b > n) a = std::max<std::int64_t>(0, a - (b - n)), b = n;
  return {a, b};
}

std::vector<std::uint32_t> MovieData::collisions(std::int64_t f) const {
  auto [a, b] = windows(f);
  std::vector<std::uint32_t> sum = run_.read_collisions(a);
  for (std::int64_t w = a + 1; w < b; ++w) {
    const auto c = run_.read_collisions(w);
    for (std::size_t i = 0; i < sum.size() && i < c.size(); ++i) sum[i] += c[i];
  }
  return sum;
}

std::vector<double> MovieData::frequency(const std::vector<std::uint32_t>& counts, std::int64_t f) const {
  auto [a, b] = windows(f);
  const double span = static_cast<double>(b - a) * tau_;
  std::vector<double> v(counts.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = counts[i] / span;
  return v;
}

std::vector<ChainLink> MovieData::chains(const std::vector<std::uint32_t>& counts, std::int64_t f) const {
  auto [a, b] = windows(f);
  std::vector<PairCount> pairs;
  for (std::int64_t w = a; w < b; ++w) {
    if (!run_.has_pairs(w)) continue;
    const auto p = run_.read_pairs(w);
    pairs.insert(pairs.end(), p.begin(), p.end());
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const PairCount& x, const PairCount& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });
  std::vector<PairCount> merged;
  for (const PairCount& p : pairs) {
    if (!merged.empty() && merged.back().i == p.i && merged.back().j == p.j) merged.back().count += p.count;
    else merged.push_back(p);
  }
  const analysis::ChainWindow w = analysis::find_chains(counts, merged, opt_.top_fraction, radius_);
  std::vector<char> kept(counts.size(), 0);
  for (std::uint32_t i : w.kept) kept[i] = 1;
  std::vector<ChainLink> links;
  for (const PairCount& p : merged)
    if (p.i < kept.size() && p.j < kept.size() && kept[p.i] && kept[p.j])
      links.push_back({p.i, p.j, static_cast<double>(p.count)});
  return links;
}

std::vector<double> MovieData::field_mean(std::size_t k, double t, std::vector<double>* mean_count) const {
  const std::size_t nb = run_.grid().size();
  const auto& times = run_.frame_times();
  const std::int64_t n = run_.frame_count();
  const double half = 0.5 * std::max(opt_.field_window, tau_);
  // Windows whose span [time, time + tau] lies inside [t - half, t + half].
  std::int64_t a = std::lower_bound(times.begin(), times.begin() + n, t - half - 1e-9 * tau_) - times.begin();
  std::int64_t b = std::upper_bound(times.begin(), times.begin() + n, t + half - tau_ + 1e-9 * tau_) - times.begin();
  if (b <= a) {  // window shorter than tau: the frame holding t
    a = std::clamp<std::int64_t>(std::upper_bound(times.begin(), times.begin() + n, t) - times.begin() - 1, 0, n - 1);
    b = a + 1;
  }
  const bool per_disk = fields_[k]->mean == FieldMean::per_disk;
  const auto& cum = cum_value_[k];
  std::vector<double> out(nb, std::nan(""));
  if (mean_count) mean_count->assign(nb, 0.0);
  for (std::size_t i = 0; i < nb; ++i) {
    const double w = cum_count_[b * nb + i] - cum_count_[a * nb + i];
    if (mean_count) (*mean_count)[i] = w / static_cast<double>(b - a);
    if (w <= 0) continue;
    const double s = cum[b * nb + i] - cum[a * nb + i];
    out[i] = per_disk ? s / w : s / static_cast<double>(b - a);
  }
  return out;
}

}  // namespace hopperflow::render
