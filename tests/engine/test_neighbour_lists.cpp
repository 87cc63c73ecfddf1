// NeighbourLists against a plain set-of-pairs model under random links,
// unlinks and incremental rebuilds (with growth past the initial capacity), and the engine's use of
// them: periodic frames stay inside the box although trajectories may run
// up to a box half-width past the edge between rebuilds.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "engine/neighbour_lists.h"
#include "engine/simulation.h"
#include "engine/standard_scenes.h"

using namespace hopperflow;
using namespace hopperflow::engine;

TEST(NeighbourLists, SymmetricWithOppositeImagesUnderRandomLinksUnlinksAndRelinks) {
  const std::uint32_t n = 40;
  NeighbourLists nl(n, 2);  // tiny blocks (one entry each): forces several growths
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> model;  // (i, j) -> image code of j seen from i
  std::mt19937 rng(5);
  int relinks = 0;
  for (int step = 0; step < 20000; ++step) {
    const std::uint32_t i = rng() % n;
    const std::uint32_t op = rng() % 4;
    auto forget = [&] {
      for (auto it = model.begin(); it != model.end();)
        it = (it->first.first == i || it->first.second == i) ? model.erase(it) : std::next(it);
    };
    if (op == 0) {
      nl.unlink(i);
      forget();
    } else if (op == 1) {
      // A rebuild: i's list replaced by a new one that keeps some partners
      // (some with the same image, some with another) and adds others.
      std::vector<std::uint32_t> fresh;
      std::set<std::uint32_t> chosen;
      for (std::uint32_t k = 0; k < nl.count(i); ++k) {
        const std::uint32_t e = nl.begin(i)[k];
        const std::uint32_t roll = rng() % 3;
        if (roll == 0) continue;  // departs
        chosen.insert(NeighbourLists::id(e));
        fresh.push_back(roll == 1 ? e : NeighbourLists::entry(NeighbourLists::id(e), rng() % 9));
      }
      for (int extra = rng() % 4; extra > 0; --extra) {
        const std::uint32_t j = rng() % n;
        if (j != i && chosen.insert(j).second) fresh.push_back(NeighbourLists::entry(j, rng() % 9));
      }
      std::shuffle(fresh.begin(), fresh.end(), rng);
      nl.relink(i, fresh.data(), static_cast<std::uint32_t>(fresh.size()));
      forget();
      for (const std::uint32_t e : fresh) {
        model[{i, NeighbourLists::id(e)}] = NeighbourLists::image(e);
        model[{NeighbourLists::id(e), i}] = 8u - NeighbourLists::image(e);
      }
      ++relinks;
    } else {
      const std::uint32_t j = rng() % n;
      if (j == i || model.count({i, j})) continue;
      const int sx = static_cast<int>(rng() % 3) - 1, sy = static_cast<int>(rng() % 3) - 1;
      nl.add_pair(i, j, NeighbourLists::code(sx, sy));
      model[{i, j}] = NeighbourLists::code(sx, sy);
      model[{j, i}] = NeighbourLists::code(-sx, -sy);
    }
  }
  std::size_t entries = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    std::set<std::uint32_t> seen;
    for (std::uint32_t k = 0; k < nl.count(i); ++k) {
      const std::uint32_t e = nl.begin(i)[k];
      const std::uint32_t j = NeighbourLists::id(e);
      ASSERT_TRUE(seen.insert(j).second) << "disk " << j << " twice in the list of " << i;
      ASSERT_TRUE(model.count({i, j})) << j << " listed for " << i << " but never linked (or unlinked)";
      EXPECT_EQ(NeighbourLists::image(e), (model[{i, j}]));
      ++entries;
    }
  }
  EXPECT_EQ(entries, model.size());
  EXPECT_GT(entries, 2u * n);  // the lists really grew past the initial capacity
  EXPECT_GT(relinks, 4000);
}

TEST(NeighbourLists, PeriodicFramesStayInsideTheBox) {
  // Fast disks in a periodic gas leave their boxes and cross the edges often.
  SceneDesc s = elastic_gas(400, 0.3, 2.0);
  s.tau = 0.01;
  Simulation sim(s);
  int frames = 0;
  sim.run([&](const Frame& f) {
    ++frames;
    for (const Vec2& p : f.position) {
      ASSERT_GE(p.x, 0.0);
      ASSERT_LT(p.x, s.width);
      ASSERT_GE(p.y, 0.0);
      ASSERT_LT(p.y, s.height);
    }
  });
  EXPECT_EQ(frames, 200);
  EXPECT_LT(sim.max_overlap(), 1e-9);
  EXPECT_GT(sim.work().box_exits, 1000u);  // many box exits happened on the way
}

// with_only shows a filtered list for the duration of the call and then
// restores the list exactly (entries, order, count).
TEST(NeighbourLists, WithOnlyFiltersForTheCallAndRestores) {
  NeighbourLists nl(6);
  for (std::uint32_t j = 1; j < 6; ++j) nl.add_pair(0, j, NeighbourLists::code(0, 0));
  const std::vector<std::uint32_t> before(nl.begin(0), nl.begin(0) + nl.count(0));
  std::vector<std::uint32_t> seen;
  nl.with_only(0, [](std::uint32_t e) { return NeighbourLists::id(e) % 2 == 1; },
               [&] { seen.assign(nl.begin(0), nl.begin(0) + nl.count(0)); });
  ASSERT_EQ(seen.size(), 3u);  // 1, 3, 5 in their order
  EXPECT_EQ(NeighbourLists::id(seen[0]), 1u);
  EXPECT_EQ(NeighbourLists::id(seen[1]), 3u);
  EXPECT_EQ(NeighbourLists::id(seen[2]), 5u);
  EXPECT_EQ(std::vector<std::uint32_t>(nl.begin(0), nl.begin(0) + nl.count(0)), before);
  EXPECT_EQ(nl.count(2), 1u);  // the partners' lists are untouched
}
