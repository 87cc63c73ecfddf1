// CellGrid against a plain model (a set of disks per cell) under random
// inserts, removals and moves, with one crowded cell that forces the blocks
// to grow several times; and the cell of a point, including the periodic
// wrap and the clamping at the edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "engine/cell_grid.h"

using namespace hopperflow::engine;

namespace {
std::vector<std::uint32_t> members(const CellGrid& g, int c) { return {g.begin(c), g.begin(c) + g.count(c)}; }
}  // namespace

TEST(CellGrid, MatchesAModelThroughRandomMovesAndGrowth) {
  const std::uint32_t n = 300;
  CellGrid g(10.0, 10.0, 2.0, false, false, n);  // 5 x 5 cells, 12 disks per cell on average
  ASSERT_EQ(g.cells(), 25);
  std::vector<std::set<std::uint32_t>> model(g.cells());
  std::vector<int> cell_of(n, -1);
  std::mt19937 rng(3);
  std::size_t crowded_max = 0;
  for (int step = 0; step < 30000; ++step) {
    const std::uint32_t d = rng() % n;
    // A third of the moves go to cell 7, so it holds far more than a block.
    const int to = rng() % 3 == 0 ? 7 : static_cast<int>(rng() % g.cells());
    if (cell_of[d] >= 0) {
      g.remove(d, cell_of[d]);
      model[cell_of[d]].erase(d);
    }
    const bool leaves = rng() % 5 == 0;  // some disks stay out of the grid for a while
    if (leaves) {
      cell_of[d] = -1;
    } else {
      // Growth keeps every cell's members in their order.
      const std::vector<std::uint32_t> before = members(g, 3);
      g.insert(d, to);
      model[to].insert(d);
      cell_of[d] = to;
      if (to != 3) {
        ASSERT_EQ(members(g, 3), before) << "step " << step;
      }
    }
    crowded_max = std::max(crowded_max, model[7].size());
    if (step % 97 == 0)
      for (int c = 0; c < g.cells(); ++c) {
        const std::vector<std::uint32_t> m = members(g, c);
        ASSERT_EQ(std::set<std::uint32_t>(m.begin(), m.end()), model[c]) << "cell " << c << " step " << step;
        ASSERT_EQ(m.size(), model[c].size()) << "a disk filed twice in cell " << c;
      }
  }
  EXPECT_GT(crowded_max, 60u);  // far beyond the first block (the mean occupancy + 4)
}

TEST(CellGrid, CellOfWrapsPeriodicAndClampsWalledDirections) {
  CellGrid g(9.0, 6.0, 3.0, true, false, 10);  // 3 x 2 cells of 3 x 3
  EXPECT_EQ(g.cell_of(0.5, 0.5), 0);
  EXPECT_EQ(g.cell_of(8.9, 5.9), 5);
  EXPECT_EQ(g.cell_of(-0.5, 1.0), 2);  // periodic in x: wraps to the last column
  EXPECT_EQ(g.cell_of(9.5, 1.0), 0);
  EXPECT_EQ(g.cell_of(1.0, -4.0), 0);  // walled in y: clamps to the first row
  EXPECT_EQ(g.cell_of(1.0, 60.0), 3);  // and to the last
  EXPECT_EQ(g.cell_of(std::nextafter(9.0, 0.0), 1.0), 2);  // L - ulp stays in the last cell
}
