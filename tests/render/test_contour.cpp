// Contours of analytic fields: isolines of a linear field sit on the exact
// lines, the bands tile the domain with the right areas, a circle's isoline
// closes into one loop.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "render/contour.h"

using namespace hopperflow;
using namespace hopperflow::render;

namespace {
ScalarGrid sample(int nx, int ny, double dx, double dy, auto f) {
  ScalarGrid g{.nx = nx, .ny = ny, .x0 = 1.0, .y0 = -2.0, .dx = dx, .dy = dy, .values = {}};
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) g.values.push_back(f(g.node(ix, iy)));
  return g;
}
double tri_area(Vec2 a, Vec2 b, Vec2 c) { return 0.5 * std::abs(cross(b - a, c - a)); }
}  // namespace

TEST(Contour, LinearFieldIsolinePositions) {
  // f = 2x + 3y: the isoline f = L is the straight line 2x + 3y = L.
  const auto g = sample(12, 9, 0.5, 0.75, [](Vec2 p) { return 2 * p.x + 3 * p.y; });
  for (double level : {-1.3, 0.0, 4.2, 9.9}) {
    const auto segs = isoline_segments(g, level);
    ASSERT_FALSE(segs.empty()) << level;
    double length = 0;
    for (const auto& s : segs) {
      EXPECT_NEAR(2 * s.a.x + 3 * s.a.y, level, 1e-9);
      EXPECT_NEAR(2 * s.b.x + 3 * s.b.y, level, 1e-9);
      length += norm(s.b - s.a);
    }
    const auto lines = isolines(g, level);
    ASSERT_EQ(lines.size(), 1u) << level;  // one connected line across the domain
    double joined = 0;
    for (std::size_t i = 1; i < lines[0].size(); ++i) joined += norm(lines[0][i] - lines[0][i - 1]);
    EXPECT_NEAR(joined, length, 1e-9);
  }
}

TEST(Contour, CircleIsAClosedLoopOfTheRightLength) {
  const auto g = sample(81, 81, 0.1, 0.1, [](Vec2 p) { return std::hypot(p.x - 5.0, p.y - 2.0); });
  const auto lines = isolines(g, 2.5);
  ASSERT_EQ(lines.size(), 1u);
  const auto& l = lines[0];
  EXPECT_NEAR(norm(l.front() - l.back()), 0.0, 1e-9);
  double len = 0;
  for (std::size_t i = 1; i < l.size(); ++i) len += norm(l[i] - l[i - 1]);
  EXPECT_NEAR(len, 2 * std::numbers::pi * 2.5, 0.01);
}

TEST(Contour, BandsTileTheDomainWithExactAreas) {
  // f = x on [1, 6] x [-2, 2]: band between levels a and b has area 4 (b - a).
  const auto g = sample(11, 9, 0.5, 0.5, [](Vec2 p) { return p.x; });
  const std::vector<double> levels = {2.0, 3.25, 5.0};
  const Bands bands = filled_bands(g, levels);
  ASSERT_EQ(bands.vertices.size(), 3 * bands.band.size());
  std::vector<double> area(levels.size() + 1, 0.0);
  for (std::size_t t = 0; t < bands.band.size(); ++t) {
    const Vec2* v = &bands.vertices[3 * t];
    area[bands.band[t]] += tri_area(v[0], v[1], v[2]);
    // Every vertex lies inside its band.
    const int b = bands.band[t];
    for (int k = 0; k < 3; ++k) {
      if (b > 0) {
        EXPECT_GE(v[k].x, levels[b - 1] - 1e-9);
      }
      if (b < 3) {
        EXPECT_LE(v[k].x, levels[b] + 1e-9);
      }
    }
  }
  EXPECT_NEAR(area[0], 4 * (2.0 - 1.0), 1e-9);
  EXPECT_NEAR(area[1], 4 * 1.25, 1e-9);
  EXPECT_NEAR(area[2], 4 * 1.75, 1e-9);
  EXPECT_NEAR(area[3], 4 * 1.0, 1e-9);
}

TEST(Contour, NanCellsAreSkippedAndBadLevelsRejected) {
  auto g = sample(3, 3, 1, 1, [](Vec2 p) { return p.x; });
  g.values[4] = std::nan("");  // centre node: all four cells touch it
  EXPECT_TRUE(filled_bands(g, std::vector<double>{2.0}).band.empty());
  EXPECT_TRUE(isoline_segments(g, 2.0).empty());
  const std::vector<double> bad = {1.0, 1.0};
  EXPECT_THROW(filled_bands(g, bad), Error);
}

TEST(Contour, NiceLevels) {
  const auto l = nice_levels(-0.37, 0.81, 6);
  ASSERT_GE(l.size(), 5u);
  EXPECT_NEAR(l[1] - l[0], 0.2, 1e-12);
  EXPECT_GE(l.front(), -0.37);
  EXPECT_LE(l.back(), 0.81);
  EXPECT_TRUE(std::find(l.begin(), l.end(), 0.0) != l.end());
}
