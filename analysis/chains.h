#pragma once
// Chains of frequently colliding disks (paper §II): in one window rank disks
// by collision count, keep the top fraction, link two kept disks when they
// collided with each other in the window, connected components = chains.
// ChainAccumulator gathers the per-window results into ChainStats.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "analysis/results.h"
#include "core/frame.h"
#include "core/vec2.h"

namespace hopperflow::analysis {

// Disjoint sets with path halving and union by size.
class UnionFind {
 public:
  explicit UnionFind(std::size_t n);
  std::uint32_t find(std::uint32_t a);
  void unite(std::uint32_t a, std::uint32_t b);

 private:
  std::vector<std::uint32_t> parent_, size_;
};

struct ChainWindow {
  std::vector<std::uint32_t> kept;                 // frequent colliders, ascending id
  std::vector<std::vector<std::uint32_t>> chains;  // components (ids ascending), largest first, then by first id
  double stress_fraction = kNaN;                   // Σ_chain pairs count·(r_i+r_j) / Σ_all pairs count·(r_i+r_j)
  double collision_fraction = kNaN;                // Σ_chain pairs count / Σ_all pairs count
};

// Chains of one window. `collisions[i]` = disk i's collision count, `pairs`
// the window's pair counts, `radius[i]` the disk radii (stress estimate).
// The kept set is the round(top_fraction·N) disks with the most collisions
// (ties by lower id; disks without collisions are never kept).
//
//   auto w = find_chains(run.read_collisions(f), run.read_pairs(f), 0.1, run.radius());
ChainWindow find_chains(std::span<const std::uint32_t> collisions, std::span<const PairCount> pairs,
                        double top_fraction, std::span<const double> radius);

// Angle in degrees in [0, 90] between the long axis of a set of points
// (largest-eigenvalue eigenvector of their gyration tensor) and the
// compressive principal axis of the stress (xx, xy, yx, yy; symmetric part,
// largest eigenvalue). nullopt for fewer than 2 points.
std::optional<double> chain_stress_angle(std::span<const Vec2> points, const double stress[4]);

// Collects windows in time order and summarises them.
class ChainAccumulator {
 public:
  ChainAccumulator(std::size_t disks, double top_fraction);
  // `positions` may be empty (no stored trajectory for this window);
  // `stress` is the window's system stress (xx, xy, yx, yy).
  void add(const ChainWindow& w, double time, std::span<const Vec2> positions, const double stress[4]);
  ChainStats finish();

 private:
  void close_runs(double until, bool all);
  ChainStats stats_;
  std::vector<double> largest_, stress_frac_, coll_frac_, angles_, overlaps_, lifetimes_;
  std::vector<std::uint8_t> member_;     // in a chain (size >= 2) in the previous window
  std::vector<double> since_;            // time the current membership run started
  std::vector<std::uint32_t> previous_;  // members of the previous window
  double last_time_ = kNaN, spacing_ = kNaN;
};

}  // namespace hopperflow::analysis
