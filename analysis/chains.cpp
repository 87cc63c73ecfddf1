#include "analysis/chains.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace hopperflow::analysis {

UnionFind::UnionFind(std::size_t n) : parent_(n), size_(n, 1) { std::iota(parent_.begin(), parent_.end(), 0u); }

std::uint32_t UnionFind::find(std::uint32_t a) {
  while (parent_[a] != a) {
    parent_[a] = parent_[parent_[a]];
    a = parent_[a];
  }
  return a;
}

void UnionFind::unite(std::uint32_t a, std::uint32_t b) {
  a = find(a);
  b = find(b);
  if (a == b) return;
  if (size_[a] < size_[b]) std::swap(a, b);
  parent_[b] = a;
  size_[a] += size_[b];
}

ChainWindow find_chains(std::span<const std::uint32_t> collisions, std::span<const PairCount> pairs,
                        double top_fraction, std::span<const double> radius) {
  ChainWindow w;
  const std::size_t n = collisions.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  const auto keep = std::min<std::size_t>(n, static_cast<std::size_t>(std::llround(top_fraction * n)));
  std::partial_sort(order.begin(), order.begin() + keep, order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return collisions[a] != collisions[b] ? collisions[a] > collisions[b] : a < b;
  });
  std::vector<std::uint8_t> kept(n, 0);
  for (std::size_t k = 0; k < keep; ++k)
    if (collisions[order[k]] > 0) {
      kept[order[k]] = 1;
      w.kept.push_back(order[k]);
    }
  std::sort(w.kept.begin(), w.kept.end());

  UnionFind uf(n);
  double chain_weight = 0, all_weight = 0, chain_count = 0, all_count = 0;
  for (const auto& p : pairs) {
    if (p.i >= n || p.j >= n) continue;
    // Equal impulse per collision assumed: a pair's share of the stress trace
    // Σ I·r is then ∝ count · |r|, |r| = r_i + r_j at contact.
    const double contact = radius.size() == n ? radius[p.i] + radius[p.j] : 1.0;
    all_weight += p.count * contact;
    all_count += p.count;
    if (kept[p.i] && kept[p.j]) {
      uf.unite(p.i, p.j);
      chain_weight += p.count * contact;
      chain_count += p.count;
    }
  }
  if (all_count > 0) {
    w.stress_fraction = chain_weight / all_weight;
    w.collision_fraction = chain_count / all_count;
  }
  std::vector<std::vector<std::uint32_t>> by_root(n);
  for (auto id : w.kept) by_root[uf.find(id)].push_back(id);
  for (auto& c : by_root)
    if (!c.empty()) w.chains.push_back(std::move(c));
  std::sort(w.chains.begin(), w.chains.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return w;
}

std::optional<double> chain_stress_angle(std::span<const Vec2> points, const double stress[4]) {
  if (points.size() < 2) return std::nullopt;
  Vec2 mean{};
  for (auto p : points) mean += p;
  mean *= 1.0 / points.size();
  Eigen::Matrix2d gyr = Eigen::Matrix2d::Zero();
  for (auto p : points) {
    const Eigen::Vector2d d(p.x - mean.x, p.y - mean.y);
    gyr += d * d.transpose();
  }
  Eigen::Matrix2d sigma;
  sigma << stress[0], 0.5 * (stress[1] + stress[2]), 0.5 * (stress[1] + stress[2]), stress[3];
  // Eigenvalues come in ascending order: column 1 is the largest.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> chain(gyr), stress_axes(sigma);
  const double c = std::abs(chain.eigenvectors().col(1).dot(stress_axes.eigenvectors().col(1)));
  return std::acos(std::min(1.0, c)) * 180.0 / M_PI;
}

ChainAccumulator::ChainAccumulator(std::size_t disks, double top_fraction) : member_(disks, 0), since_(disks, 0.0) {
  stats_.top_fraction = top_fraction;
  stats_.orientation_histogram.assign(9, 0.0);
}

void ChainAccumulator::close_runs(double until, bool all) {
  for (std::size_t i = 0; i < member_.size(); ++i)
    if (member_[i] && all) {
      lifetimes_.push_back(until - since_[i]);
      member_[i] = 0;
    }
  previous_.clear();
}

void ChainAccumulator::add(const ChainWindow& w, double time, std::span<const Vec2> positions, const double stress[4]) {
  ++stats_.windows;
  if (std::isfinite(last_time_)) {
    if (!std::isfinite(spacing_)) spacing_ = time - last_time_;
    // A gap in the stored windows breaks persistence: close every run.
    if (time - last_time_ > 1.5 * spacing_) close_runs(last_time_ + spacing_, true);
  }
  std::int64_t largest = 0;
  std::vector<std::uint32_t> members;
  for (const auto& c : w.chains) {
    const auto s = static_cast<std::int64_t>(c.size());
    if (stats_.size_histogram.size() <= static_cast<std::size_t>(s)) stats_.size_histogram.resize(s + 1, 0);
    ++stats_.size_histogram[s];
    largest = std::max(largest, s);
    if (s >= 2) members.insert(members.end(), c.begin(), c.end());
    if (s >= 3 && positions.size() == member_.size()) {
      std::vector<Vec2> pts;
      for (auto id : c) pts.push_back(positions[id]);
      if (auto a = chain_stress_angle(pts, stress)) {
        angles_.push_back(*a);
        stats_.orientation_histogram[std::min(8, static_cast<int>(*a / 10.0))] += 1;
      }
    }
  }
  if (!positions.empty()) ++stats_.windows_with_positions;
  largest_.push_back(static_cast<double>(largest));
  stats_.largest_ever = std::max(stats_.largest_ever, largest);
  if (std::isfinite(w.stress_fraction)) stress_frac_.push_back(w.stress_fraction);
  if (std::isfinite(w.collision_fraction)) coll_frac_.push_back(w.collision_fraction);

  std::sort(members.begin(), members.end());
  if (!previous_.empty() || !members.empty()) {
    if (std::isfinite(last_time_) && !(time - last_time_ > 1.5 * spacing_) && stats_.windows > 1) {
      std::vector<std::uint32_t> common;
      std::set_intersection(members.begin(), members.end(), previous_.begin(), previous_.end(),
                            std::back_inserter(common));
      const double uni = static_cast<double>(members.size() + previous_.size() - common.size());
      if (uni > 0) overlaps_.push_back(common.size() / uni);
    }
  }
  std::vector<std::uint8_t> now(member_.size(), 0);
  for (auto id : members) now[id] = 1;
  for (std::size_t i = 0; i < member_.size(); ++i) {
    if (now[i] && !member_[i]) since_[i] = time;
    if (!now[i] && member_[i]) lifetimes_.push_back(time - since_[i]);
    member_[i] = now[i];
  }
  previous_ = std::move(members);
  last_time_ = time;
}

namespace {

// Mean of a time-ordered list; error from 10 contiguous blocks (consecutive
// windows are correlated, so the plain standard error would be too small).
Value mean_with_error(const std::vector<double>& v, std::string_view none) {
  if (v.empty()) return {kNaN, kNaN, std::string(none)};
  double m = 0;
  for (double x : v) m += x;
  m /= v.size();
  constexpr std::size_t kBlocks = 10;
  if (v.size() < 2 * kBlocks) return {m, kNaN, {}};
  double s2 = 0;
  for (std::size_t b = 0; b < kBlocks; ++b) {
    const std::size_t lo = v.size() * b / kBlocks, hi = v.size() * (b + 1) / kBlocks;
    double bm = 0;
    for (std::size_t i = lo; i < hi; ++i) bm += v[i];
    bm /= hi - lo;
    s2 += (bm - m) * (bm - m);
  }
  return {m, std::sqrt(s2 / (kBlocks - 1) / kBlocks), {}};
}

}  // namespace

ChainStats ChainAccumulator::finish() {
  if (std::isfinite(last_time_)) close_runs(last_time_ + (std::isfinite(spacing_) ? spacing_ : 0.0), true);
  double chains = 0, disks = 0;
  for (std::size_t s = 2; s < stats_.size_histogram.size(); ++s) {
    chains += stats_.size_histogram[s];
    disks += s * static_cast<double>(stats_.size_histogram[s]);
  }
  stats_.mean_size = chains > 0 ? disks / chains : kNaN;
  stats_.largest = mean_with_error(largest_, "no windows with stored pairs");
  stats_.stress_fraction = mean_with_error(stress_frac_, "no collisions in the analysed windows");
  stats_.collision_fraction = mean_with_error(coll_frac_, "no collisions in the analysed windows");
  stats_.orientation_deg = mean_with_error(angles_, "no chains of 3+ disks in windows with stored positions");
  stats_.overlap = mean_with_error(overlaps_, "fewer than two consecutive windows with chains");
  stats_.lifetime = mean_with_error(lifetimes_, "no chain memberships");
  const double total = std::accumulate(stats_.orientation_histogram.begin(), stats_.orientation_histogram.end(), 0.0);
  if (total > 0)
    for (auto& h : stats_.orientation_histogram) h /= total;
  return stats_;
}

}  // namespace hopperflow::analysis
