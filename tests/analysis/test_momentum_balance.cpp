// Momentum balance on synthetic stress maps with known gradients, where the
// boxes at the walls read low as the collisional box stress does there (it
// holds only disk–disk impulses, not the walls' share).
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/field_stats.h"
#include "analysis/region.h"

namespace hopperflow::analysis {
namespace {

constexpr double kWidth = 20, kHeight = 76.5, kBox = 2, kReach = 1.2;  // reach: the larger disk diameter

// σ_xy = a (x - W/2), σ_yy = b (H - y) with exact gradients a and -b, and
// every wall box holding only `wall_share` of its stress.
FieldMaps synthetic_maps(double a, double b, double wall_share) {
  FieldMaps m;
  m.grid = FieldGrid::make(kBox, kWidth, kHeight);
  const auto& g = m.grid;
  for (auto* v : {&m.count, &m.vx, &m.vy, &m.sxx, &m.sxy, &m.syx, &m.syy, &m.phi, &m.ncoll}) v->assign(g.size(), 0.0);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const auto c = g.index(ix, iy);
      const double share = is_wall_box(g, ix, iy, kReach) ? wall_share : 1.0;
      m.sxy[c] = m.syx[c] = share * a * (g.x_center(ix) - kWidth / 2);
      m.syy[c] = share * b * (kHeight - g.y_center(iy));
      m.phi[c] = 0.8;
    }
  return m;
}

TEST(MomentumBalance, WallBoxesAreTheOuterRingOfTheGrid) {
  const auto g = FieldGrid::make(kBox, kWidth, kHeight);
  EXPECT_TRUE(is_wall_box(g, 0, 10, kReach));
  EXPECT_TRUE(is_wall_box(g, 9, 10, kReach));
  EXPECT_FALSE(is_wall_box(g, 1, 10, kReach));
  EXPECT_FALSE(is_wall_box(g, 8, 10, kReach));
  EXPECT_TRUE(is_wall_box(g, 4, 0, kReach));    // on the base
  EXPECT_FALSE(is_wall_box(g, 4, 1, kReach));
  EXPECT_TRUE(is_wall_box(g, 4, g.ny - 1, kReach));  // the cut top row
  EXPECT_TRUE(is_wall_box(g, 4, g.ny - 2, kReach));  // 74..76 reaches within 1.2 of 76.5
  // A box wider than the reach is a wall box only where it touches.
  EXPECT_TRUE(is_wall_box(FieldGrid::make(1.0, 20, 76.5), 1, 10, kReach));  // 1..2 is within 1.2 of x = 0
}

TEST(MomentumBalance, GradientsNextToWallsAreExact) {
  const double a = -0.04, b = 0.03;  // ∂xσxy = a, ∂yσyy = -b
  // Region next to both side walls (margin 2) and one row above the base row.
  const auto maps = synthetic_maps(a, b, 0.5);
  const Region r = make_region(maps.grid, 3, 41, 2, "test");
  ASSERT_EQ(r.ix0, 1);
  ASSERT_EQ(r.ix1, 8);
  ASSERT_EQ(r.iy0, 1);
  const auto mb = momentum_balance(maps, r, 1.3, 1.0, kReach);
  EXPECT_NEAR(mb.dx_sxy.value, a, 1e-12);
  EXPECT_NEAR(mb.dx_syx.value, a, 1e-12);
  EXPECT_NEAR(mb.dy_syy.value, -b, 1e-12);
  EXPECT_NEAR(mb.phi, 0.8, 1e-12);
  EXPECT_NEAR(mb.weight_density.value, 0.8 * 1.3, 1e-12);
}

TEST(MomentumBalance, CentredStencilsIntoWallBoxesWouldBeBiasedLow) {
  // The same field with the wall boxes' stress complete: the result does not
  // depend on what the wall boxes hold.
  const double a = -0.04, b = 0.03;
  const Region r = make_region(FieldGrid::make(kBox, kWidth, kHeight), 3, 41, 2, "test");
  const auto low = momentum_balance(synthetic_maps(a, b, 0.5), r, 1, 1, kReach);
  const auto full = momentum_balance(synthetic_maps(a, b, 1.0), r, 1, 1, kReach);
  EXPECT_DOUBLE_EQ(low.dx_sxy.value, full.dx_sxy.value);
  EXPECT_DOUBLE_EQ(low.dy_syy.value, full.dy_syy.value);
  // Reaching into them (no wall reach) the half-strength wall boxes pull |∂xσxy| down:
  // mean of centred differences over columns 1..8 = (σ9 + σ8 - σ1 - σ0) / (2·2·8) per row.
  const auto naive = momentum_balance(synthetic_maps(a, b, 0.5), r, 1, 1, 0.0);
  const double expected = a * (0.5 * 9 + 7 - (-7) - 0.5 * (-9)) / 32.0;
  EXPECT_NEAR(naive.dx_sxy.value, expected, 1e-12);
  EXPECT_LT(std::abs(naive.dx_sxy.value), 0.9 * std::abs(a));
}

TEST(MomentumBalance, ARegionOfWallBoxesOnlyHasNoGradient) {
  const auto maps = synthetic_maps(-0.04, 0.03, 0.5);
  const Region r = make_region(maps.grid, 3, 41, 0, "test");  // columns 0..9
  const auto mb = momentum_balance(maps, r, 1, 1, kReach);
  // Columns 0 and 9 are wall boxes: left out; the others give the exact gradient.
  EXPECT_NEAR(mb.dx_sxy.value, -0.04, 1e-12);
}

}  // namespace
}  // namespace hopperflow::analysis
