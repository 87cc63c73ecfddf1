// Chain detection on hand-built collision graphs.
#include <gtest/gtest.h>

#include "analysis/chains.h"

namespace hopperflow::analysis {
namespace {

TEST(UnionFind, JoinsComponents) {
  UnionFind uf(6);
  uf.unite(0, 1);
  uf.unite(2, 3);
  uf.unite(1, 3);
  EXPECT_EQ(uf.find(0), uf.find(2));
  EXPECT_NE(uf.find(0), uf.find(4));
  EXPECT_NE(uf.find(4), uf.find(5));
}

// 20 disks; top 25% = disks 0..4 (counts 50..46), the rest collide less.
struct Graph {
  std::vector<std::uint32_t> collisions;
  std::vector<PairCount> pairs;
  std::vector<double> radius;
  Graph() : collisions(20), radius(20, 0.5) {
    for (std::uint32_t i = 0; i < 20; ++i) collisions[i] = i < 5 ? 50 - i : 10 + i % 3;
    pairs = {{0, 1, 4}, {0, 5, 3}, {1, 2, 2}, {3, 4, 5}, {6, 7, 6}};
  }
};

TEST(FindChains, ComponentsOfFrequentColliders) {
  Graph g;
  const auto w = find_chains(g.collisions, g.pairs, 0.25, g.radius);
  EXPECT_EQ(w.kept, (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
  ASSERT_EQ(w.chains.size(), 2u);
  EXPECT_EQ(w.chains[0], (std::vector<std::uint32_t>{0, 1, 2}));  // 0-1-2 (0-5 drops: 5 is not kept)
  EXPECT_EQ(w.chains[1], (std::vector<std::uint32_t>{3, 4}));
  // Equal radii: stress share = collision share = (4 + 2 + 5) / 20.
  EXPECT_DOUBLE_EQ(w.collision_fraction, 11.0 / 20.0);
  EXPECT_DOUBLE_EQ(w.stress_fraction, 11.0 / 20.0);
}

TEST(FindChains, StressShareWeightsContactDistance) {
  Graph g;
  g.radius[3] = g.radius[4] = 1.0;  // pair 3-4 touches at distance 2 instead of 1
  const auto w = find_chains(g.collisions, g.pairs, 0.25, g.radius);
  EXPECT_DOUBLE_EQ(w.stress_fraction, (4 + 2 + 5 * 2.0) / (4 + 3 + 2 + 5 * 2.0 + 6));
  EXPECT_DOUBLE_EQ(w.collision_fraction, 11.0 / 20.0);
}

TEST(FindChains, TiesByIdAndSilentDisksNeverKept) {
  std::vector<std::uint32_t> counts{3, 3, 3, 0, 0, 0, 0, 0, 0, 0};
  const std::vector<PairCount> pairs{{0, 1, 3}, {1, 2, 3}};
  const std::vector<double> radius(10, 0.5);
  auto w = find_chains(counts, pairs, 0.2, radius);  // keep 2 of the three tied
  EXPECT_EQ(w.kept, (std::vector<std::uint32_t>{0, 1}));
  ASSERT_EQ(w.chains.size(), 1u);
  w = find_chains(counts, pairs, 0.6, radius);  // 6 allowed, only 3 collided
  EXPECT_EQ(w.kept.size(), 3u);
  ASSERT_EQ(w.chains.size(), 1u);
  EXPECT_EQ(w.chains[0].size(), 3u);
}

TEST(ChainStressAngle, AlignedAndPerpendicular) {
  const std::vector<Vec2> along_x{{0, 0}, {1, 0.01}, {2, -0.01}, {3, 0}};
  const double sxx_dominant[4] = {5, 0, 0, 1}, syy_dominant[4] = {1, 0, 0, 5}, diagonal[4] = {2, 1, 1, 2};
  EXPECT_NEAR(*chain_stress_angle(along_x, sxx_dominant), 0.0, 1.0);
  EXPECT_NEAR(*chain_stress_angle(along_x, syy_dominant), 90.0, 1.0);
  EXPECT_NEAR(*chain_stress_angle(along_x, diagonal), 45.0, 1.0);  // principal axis along (1,1)
  EXPECT_FALSE(chain_stress_angle(std::vector<Vec2>{{0, 0}}, diagonal).has_value());
}

TEST(ChainAccumulator, PersistenceAndLifetime) {
  Graph g;
  const double stress[4] = {1, 0, 0, 5};
  std::vector<Vec2> pos(20);
  for (int i = 0; i < 20; ++i) pos[i] = {0.0, static_cast<double>(i)};  // chains lie along y
  ChainAccumulator acc(20, 0.25);
  const auto w = find_chains(g.collisions, g.pairs, 0.25, g.radius);
  acc.add(w, 0.0, pos, stress);
  acc.add(w, 0.1, {}, stress);  // same chains again, no positions stored
  Graph h;
  h.pairs = {{0, 1, 4}};  // only 0-1 remains linked
  acc.add(find_chains(h.collisions, h.pairs, 0.25, h.radius), 0.2, {}, stress);
  const ChainStats s = acc.finish();
  EXPECT_EQ(s.windows, 3);
  EXPECT_EQ(s.windows_with_positions, 1);
  EXPECT_EQ(s.largest_ever, 3);
  EXPECT_NEAR(s.largest.value, (3 + 3 + 2) / 3.0, 1e-12);
  // Chains of size 2, 3 twice each, then one of size 2 plus three singletons.
  ASSERT_GE(s.size_histogram.size(), 4u);
  EXPECT_EQ(s.size_histogram[1], 3);
  EXPECT_EQ(s.size_histogram[2], 3);
  EXPECT_EQ(s.size_histogram[3], 2);
  // Jaccard overlaps: 5/5 then 2/5.
  EXPECT_NEAR(s.overlap.value, (1.0 + 0.4) / 2, 1e-12);
  // Memberships: disks 0,1 for 3 windows, 2,3,4 for 2 windows (0.1 each).
  EXPECT_NEAR(s.lifetime.value, (2 * 0.3 + 3 * 0.2) / 5, 1e-12);
  // The one 3-disk chain with positions lies along y, stress principal axis is y.
  EXPECT_NEAR(s.orientation_deg.value, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(s.orientation_histogram[0], 1.0);
}

}  // namespace
}  // namespace hopperflow::analysis
