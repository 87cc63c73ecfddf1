// The hopper of a movie frame on a synthetic hopper: disks land where the
// world->screen map puts them, with the colormap colour of their value (also
// on a log scale); a field map colours negative and positive boxes with the
// two ends of a diverging map and never mixes them with disk colours; chains
// draw dark segments; the hopper keeps its aspect ratio inside its box.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/error.h"
#include "render/colormap.h"
#include "render/hopper_view.h"
#include "test_util.h"

using namespace hopperflow;
using namespace hopperflow::render;

namespace {
// Draws the view filling the whole context.
Image draw(GlContext& gl, HopperView& view, const HopperFrame& f) {
  Canvas c(gl);
  view.place({0, 0}, {static_cast<double>(gl.width()), static_cast<double>(gl.height())});
  c.clear({1, 1, 1, 1});
  view.draw(c, f);
  return c.read();
}
SceneDesc small_hopper() {
  SceneDesc s;
  s.width = 10;
  s.height = 30;
  s.opening = 3;
  return s;
}
}  // namespace

TEST(HopperView, DisksAtTheirPlaceInTheirColour) {
  GlContext gl(640, 480);
  const SceneDesc scene = small_hopper();
  HopperView view(scene, {.disks = {.colormap = "viridis", .lo = 0, .hi = 10}});
  const std::vector<Vec2> pos = {{2, 3}, {7, 20}, {5, 10}};
  const std::vector<double> radius = {0.5, 0.6, 0.5};
  const std::vector<double> value = {0, 10, 5};
  Image img = draw(gl, view, {.time = 12.5, .position = pos, .radius = radius, .disk_value = value});
  // Aspect preserved: 10 x 30 world units -> scale() px per unit both ways.
  const Vec2 a = view.to_screen({0, 0}), b = view.to_screen({10, 30});
  EXPECT_NEAR((b.x - a.x) / (a.y - b.y), 10.0 / 30.0, 1e-9);
  EXPECT_GT(a.y, b.y);  // y up in the world, down on screen
  EXPECT_GE(b.y, 0);
  EXPECT_LE(a.y, 480);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const Vec2 p = view.to_screen(pos[i]);
    const Rgba8 want = colormap("viridis").rgba8(value[i], 0, 10);
    const Rgba8 got = img.at(static_cast<int>(p.x), static_cast<int>(p.y));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 2) << "disk " << i << " channel " << c;
  }
  // Empty hopper interior is light grey, not disk-coloured.
  const Vec2 empty = view.to_screen({8, 5});
  EXPECT_GT(img.at(static_cast<int>(empty.x), static_cast<int>(empty.y))[0], 200);
}

TEST(HopperView, LogScaleColoursByDecade) {
  GlContext gl(320, 480);
  const SceneDesc scene = small_hopper();
  HopperView view(scene, {.disks = {.colormap = "viridis", .lo = 1, .hi = 100, .log = true}});
  const std::vector<Vec2> pos = {{2, 3}, {7, 20}, {5, 10}};
  const std::vector<double> radius = {0.8, 0.8, 0.8};
  const std::vector<double> value = {0, 10, 100};  // 0 sits at the bottom of a log scale
  Image img = draw(gl, view, {.time = 0, .position = pos, .radius = radius, .disk_value = value});
  const double t[] = {0, 0.5, 1};
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const Vec2 p = view.to_screen(pos[i]);
    const Rgba8 want = colormap("viridis").rgba8(t[i], 0, 1);
    const Rgba8 got = img.at(static_cast<int>(p.x), static_cast<int>(p.y));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 2) << "disk " << i << " channel " << c;
  }
}

TEST(HopperView, KeepsTheAspectRatioInAnyBox) {
  const SceneDesc scene = small_hopper();
  HopperView view(scene, {});
  for (Vec2 box : {Vec2{1000, 300}, Vec2{100, 900}, Vec2{333, 333}}) {
    view.place({10, 20}, box);
    const Vec2 size = view.size(), tl = view.top_left();
    EXPECT_NEAR(size.y / size.x, 3.0, 1e-9);
    EXPECT_TRUE(std::abs(size.x - box.x) < 1e-9 || std::abs(size.y - box.y) < 1e-9);  // fills one way
    EXPECT_GE(tl.x, 10 - 1);
    EXPECT_GE(tl.y, 20 - 1);
    EXPECT_LE(tl.x + size.x, 10 + box.x + 1);
    EXPECT_LE(tl.y + size.y, 20 + box.y + 1);
  }
}

TEST(HopperView, FunnelWallsShadeTheSolidBelowThem) {
  // 45-degree funnel in the 10 x 30 box with A = 3: walls from (3.5, 0) up to
  // (0, 3.5) and from (6.5, 0) up to (10, 3.5). Below a wall the solid is a
  // darker grey than the open interior above it; the opening stays open.
  GlContext gl(640, 480);
  SceneDesc scene = small_hopper();
  scene.funnel_angle = 45;
  HopperView view(scene, {.disks = {.colormap = "viridis", .lo = 0, .hi = 10}});
  Image img = draw(gl, view, {.time = 0});
  auto red = [&](Vec2 world) {
    const Vec2 p = view.to_screen(world);
    return static_cast<int>(img.at(static_cast<int>(p.x), static_cast<int>(p.y))[0]);
  };
  const int open = red({5, 10});
  EXPECT_GT(open, 200);
  EXPECT_LT(red({0.8, 0.8}), open - 20);  // under the left wall
  EXPECT_LT(red({9.2, 0.8}), open - 20);  // under the right wall
  EXPECT_NEAR(red({2.0, 3.0}), open, 3);  // above the left wall
  EXPECT_NEAR(red({5.0, 0.8}), open, 3);  // over the opening
}

TEST(HopperView, FieldMapColoursBySignWithoutDisks) {
  GlContext gl(480, 640);
  const SceneDesc scene = small_hopper();
  const FieldGrid grid = FieldGrid::make(2.0, scene.width, scene.height);
  std::vector<double> field(grid.size());
  for (int iy = 0; iy < grid.ny; ++iy)
    for (int ix = 0; ix < grid.nx; ++ix) field[grid.index(ix, iy)] = grid.y_center(iy) < 15 ? -2.0 : 2.0;
  HopperView map(scene, {.field = FieldDraw::Map, .field_scale = {.colormap = "coolwarm", .lo = -1, .hi = 1}});
  const std::vector<Vec2> pos = {{2, 5}, {8, 22}};
  const std::vector<double> radius = {0.8, 0.8}, value = {1, 1};
  Image img = draw(gl, map, {.time = 1, .position = pos, .radius = radius, .disk_value = value, .grid = &grid,
                             .field = field});
  auto at = [&](const HopperView& v, const Image& im, Vec2 w) {
    const Vec2 p = v.to_screen(w);
    return im.at(static_cast<int>(p.x), static_cast<int>(p.y));
  };
  // Beyond the range: the opaque ends of the diverging map, exactly (no disk
  // colour, no blending), also where the disks are.
  const Rgba8 blue = colormap("coolwarm").rgba8(0, 0, 1), red = colormap("coolwarm").rgba8(1, 0, 1);
  for (Vec2 w : {Vec2{5, 5}, Vec2{2, 5}}) {
    const Rgba8 p = at(map, img, w);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], blue[c], 2) << c;
  }
  for (Vec2 w : {Vec2{5, 22}, Vec2{8, 22}}) {
    const Rgba8 p = at(map, img, w);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], red[c], 2) << c;
  }
}

TEST(HopperView, ChainsAndIsolinesOverDisks) {
  GlContext gl(480, 640);
  const SceneDesc scene = small_hopper();
  const FieldGrid grid = FieldGrid::make(2.0, scene.width, scene.height);
  std::vector<double> field(grid.size());
  for (int iy = 0; iy < grid.ny; ++iy)
    for (int ix = 0; ix < grid.nx; ++ix) field[grid.index(ix, iy)] = grid.y_center(iy) - 15;
  HopperView view(scene, {.disks = {.colormap = "viridis", .lo = 0, .hi = 1}, .field = FieldDraw::Isolines,
                          .field_scale = {.colormap = "coolwarm", .lo = -10, .hi = 10},
                          .field_levels = {-5, 0, 5}, .chains = true, .chain_max_weight = 1});
  const std::vector<Vec2> pos = {{2, 25}, {8, 25}, {5, 10}};
  const std::vector<double> radius = {0.5, 0.5, 0.5}, value = {1, 1, 0};
  const std::vector<ChainLink> links = {{0, 1, 1.0}};
  Image img = draw(gl, view, {.time = 1, .position = pos, .radius = radius, .disk_value = value, .grid = &grid,
                              .field = field, .chains = links});
  auto at = [&](Vec2 w) {
    const Vec2 p = view.to_screen(w);
    return img.at(static_cast<int>(p.x), static_cast<int>(p.y));
  };
  const Rgba8 pm = at({5, 25});  // on the chain segment between the two disks
  EXPECT_LT(pm[0] + pm[1] + pm[2], 150);
  const Rgba8 zero = at({7, 15});  // on the zero isoline: black
  EXPECT_LT(zero[0] + zero[1] + zero[2], 120);
  const Rgba8 off = at({7, 12.5});  // between isolines: the light interior, untinted
  EXPECT_GT(off[0], 200);
  EXPECT_NEAR(off[0], off[2], 3);
}

// A periodic box: a disk across the left edge shows its cut-off part at the
// right edge, nothing is drawn outside the box, and a chain link between
// disks touching through the edge stays short (it does not cross the box).
TEST(HopperView, PeriodicImagesWrapAndAreClipped) {
  GlContext gl(480, 640);
  SceneDesc scene = small_hopper();
  scene.periodic_x = true;
  HopperView view(scene, {.disks = {.colormap = "viridis", .lo = 0, .hi = 1}, .chains = true, .chain_max_weight = 1});
  const std::vector<Vec2> pos = {{0.2, 20}, {9.6, 20}, {0.2, 10}};
  const std::vector<double> radius = {0.6, 0.5, 0.6}, value = {1, 1, 1};
  const std::vector<ChainLink> links = {{0, 1, 1.0}};
  // A margin round the box, so that "outside" is on the image.
  Canvas c(gl);
  view.place({40, 40}, {400, 560});
  c.clear({1, 1, 1, 1});
  view.draw(c, {.time = 1, .position = pos, .radius = radius, .disk_value = value, .chains = links});
  Image img = c.read();
  auto at = [&](Vec2 w) {
    const Vec2 p = view.to_screen(w);
    return img.at(static_cast<int>(p.x), static_cast<int>(p.y));
  };
  const Rgba8 disk = colormap("viridis").rgba8(1, 0, 1);
  const Rgba8 image = at({9.85, 10});   // disk 2's part past x = 0, back at the right edge
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(image[ch], disk[ch], 2) << "channel " << ch;
  const Rgba8 outside = at({-0.25, 10});  // left of the box: white page, not disk
  EXPECT_GT(outside[0] + outside[1] + outside[2], 3 * 245);
  const Rgba8 middle = at({5, 20});  // the 0-1 link goes through the edge, not across the box
  EXPECT_GT(middle[0] + middle[1] + middle[2], 3 * 200);
}

TEST(HopperView, BadStylesAreClearErrors) {
  const SceneDesc scene = small_hopper();
  EXPECT_THROW(HopperView(scene, {.disks = {.colormap = "jet"}}), Error);
  EXPECT_THROW(HopperView(scene, {.disks = {.colormap = "viridis", .lo = 2, .hi = 2}}), Error);
  EXPECT_THROW(HopperView(scene, {.disks = {.colormap = "viridis", .lo = 0, .hi = 2, .log = true}}), Error);
}

// A small golden hopper (disks, isolines, chains), compared with a
// tolerance. Regenerate after an intended change with HOPPER_UPDATE_GOLDEN=1
// (the test then writes the file and skips its comparison) and look at
// tests/render/golden/hopper_frame.png.
TEST(HopperView, GoldenFrame) {
  GlContext gl(160, 240);
  const SceneDesc scene = small_hopper();
  const FieldGrid grid = FieldGrid::make(2.0, scene.width, scene.height);
  std::vector<double> field(grid.size());
  for (int iy = 0; iy < grid.ny; ++iy)
    for (int ix = 0; ix < grid.nx; ++ix)
      field[grid.index(ix, iy)] = iy > 11 ? std::nan("") : std::sin(0.6 * grid.x_center(ix)) * (1 - grid.y_center(iy) / 24);
  std::vector<Vec2> pos;
  std::vector<double> radius, value;
  for (int i = 0; i < 120; ++i) {
    pos.push_back({0.6 + 1.1 * (i % 9) + 0.55 * ((i / 9) % 2), 0.6 + 0.95 * (i / 9)});
    radius.push_back(i % 3 ? 0.5 : 0.6);
    value.push_back(1 + (i * 37) % 50);
  }
  const std::vector<ChainLink> links = {{10, 11, 1}, {11, 21, 3}, {21, 30, 5}, {60, 61, 2}};
  HopperView view(scene, {.disks = {.colormap = "viridis", .lo = 1, .hi = 50, .log = true},
                          .field = FieldDraw::Isolines, .field_scale = {.colormap = "coolwarm", .lo = -1, .hi = 1},
                          .field_levels = {-0.5, 0, 0.5}, .chains = true, .chain_max_weight = 5});
  Image img = draw(gl, view, {.time = 42.25, .position = pos, .radius = radius, .disk_value = value, .grid = &grid,
                              .field = field, .chains = links});
  const auto golden = std::filesystem::path(HOPPER_GOLDEN_DIR) / "hopper_frame.png";
  if (const char* up = std::getenv("HOPPER_UPDATE_GOLDEN"); up && std::string(up) == "1") {
    write_png(golden, img);
    GTEST_SKIP() << "golden image updated: " << golden << " (look at it)";
  }
  ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " missing (HOPPER_UPDATE_GOLDEN=1 creates it)";
  const Image want = read_png(golden).image;
  ASSERT_EQ(want.width, img.width);
  ASSERT_EQ(want.height, img.height);
  const auto diff = hopperflow::testing::golden_difference(img, want);
  EXPECT_LT(diff.mean, 1.0);             // mean |difference| per channel
  EXPECT_LT(diff.off_fraction, 0.005);   // pixels clearly different
}
