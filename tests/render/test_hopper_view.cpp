// The movie frame on a synthetic hopper: disks land where the world->screen
// map puts them, with the colormap colour of their value; the overlay tints
// positive and negative regions differently; chains draw dark segments;
// the frame keeps the hopper's aspect ratio and stays inside the image.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/error.h"
#include "render/colormap.h"
#include "render/hopper_view.h"

using namespace hopperflow;
using namespace hopperflow::render;

namespace {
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
  HopperView view(gl, scene, {.disk_lo = 0, .disk_hi = 10});
  const std::vector<Vec2> pos = {{2, 3}, {7, 20}, {5, 10}};
  const std::vector<double> radius = {0.5, 0.6, 0.5};
  const std::vector<double> value = {0, 10, 5};
  Image img;
  view.render({.time = 12.5, .position = pos, .radius = radius, .disk_value = value}, img);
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

TEST(HopperView, FunnelWallsShadeTheSolidBelowThem) {
  // 45-degree funnel in the 10 x 30 box with A = 3: walls from (3.5, 0) up to
  // (0, 3.5) and from (6.5, 0) up to (10, 3.5). Below a wall the solid is a
  // darker grey than the open interior above it; the opening stays open.
  GlContext gl(640, 480);
  SceneDesc scene = small_hopper();
  scene.funnel_angle = 45;
  HopperView view(gl, scene, {.disk_lo = 0, .disk_hi = 10});
  Image img;
  view.render({.time = 0}, img);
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

TEST(HopperView, OverlayTintsBySignAndChainsAreDrawn) {
  GlContext gl(480, 640);
  const SceneDesc scene = small_hopper();
  const FieldGrid grid = FieldGrid::make(2.0, scene.width, scene.height);
  std::vector<double> field(grid.size());
  for (int iy = 0; iy < grid.ny; ++iy)
    for (int ix = 0; ix < grid.nx; ++ix) field[grid.index(ix, iy)] = grid.y_center(iy) < 15 ? -1.0 : 1.0;
  HopperView view(gl, scene,
                  {.disk_lo = 0, .disk_hi = 1, .overlay = true, .overlay_lo = -1, .overlay_hi = 1, .overlay_alpha = 0.6,
                   .chains = true, .chain_max_weight = 1});
  const std::vector<Vec2> pos = {{2, 25}, {8, 25}};
  const std::vector<double> radius = {0.5, 0.5}, value = {1, 1};
  const std::vector<ChainLink> links = {{0, 1, 1.0}};
  Image img;
  view.render({.time = 1, .position = pos, .radius = radius, .disk_value = value, .grid = &grid, .field = field,
               .chains = links},
              img);
  const Vec2 low = view.to_screen({5, 5}), high = view.to_screen({5, 22});
  const Rgba8 pl = img.at(static_cast<int>(low.x), static_cast<int>(low.y));
  const Rgba8 ph = img.at(static_cast<int>(high.x), static_cast<int>(high.y));
  EXPECT_GT(pl[2], pl[0] + 30);  // negative: blue
  EXPECT_GT(ph[0], ph[2] + 30);  // positive: red
  const Vec2 mid = view.to_screen({5, 25});  // on the chain segment between the two disks
  const Rgba8 pm = img.at(static_cast<int>(mid.x), static_cast<int>(mid.y));
  EXPECT_LT(pm[0] + pm[1] + pm[2], 150);
}

// A periodic box: a disk across the left edge shows its cut-off part at the
// right edge, nothing is drawn outside the box, and a chain link between
// disks touching through the edge stays short (it does not cross the box).
TEST(HopperView, PeriodicImagesWrapAndAreClipped) {
  GlContext gl(480, 640);
  SceneDesc scene = small_hopper();
  scene.periodic_x = true;
  HopperView view(gl, scene, {.disk_lo = 0, .disk_hi = 1, .chains = true, .chain_max_weight = 1});
  const std::vector<Vec2> pos = {{0.2, 20}, {9.6, 20}, {0.2, 10}};
  const std::vector<double> radius = {0.6, 0.5, 0.6}, value = {1, 1, 1};
  const std::vector<ChainLink> links = {{0, 1, 1.0}};
  Image img;
  view.render({.time = 1, .position = pos, .radius = radius, .disk_value = value, .chains = links}, img);
  auto at = [&](Vec2 w) {
    const Vec2 p = view.to_screen(w);
    return img.at(static_cast<int>(p.x), static_cast<int>(p.y));
  };
  const Rgba8 disk = colormap("viridis").rgba8(1, 0, 1);
  const Rgba8 image = at({9.85, 10});   // disk 2's part past x = 0, back at the right edge
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(image[c], disk[c], 2) << "channel " << c;
  const Rgba8 outside = at({-0.25, 10});  // left of the box: white page, not disk
  EXPECT_GT(outside[0] + outside[1] + outside[2], 3 * 245);
  const Rgba8 middle = at({5, 20});  // the 0-1 link goes through the edge, not across the box
  EXPECT_GT(middle[0] + middle[1] + middle[2], 3 * 200);
}

TEST(HopperView, BadStylesAreClearErrors) {
  GlContext gl(64, 64);
  const SceneDesc scene = small_hopper();
  EXPECT_THROW(HopperView(gl, scene, {.disk_colormap = "jet"}), Error);
  EXPECT_THROW(HopperView(gl, scene, {.disk_lo = 2, .disk_hi = 2}), Error);
}

// A small golden frame (disks, overlay, chains, colorbars, text), compared with
// a tolerance. Regenerate after an intended change with HOPPER_UPDATE_GOLDEN=1
// and look at tests/render/golden/hopper_frame.png.
TEST(HopperView, GoldenFrame) {
  GlContext gl(320, 240);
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
    value.push_back((i * 37) % 50);
  }
  const std::vector<ChainLink> links = {{10, 11, 1}, {11, 21, 3}, {21, 30, 5}, {60, 61, 2}};
  HopperView view(gl, scene,
                  {.title = "golden", .disk_lo = 0, .disk_hi = 50, .overlay = true, .overlay_lo = -1, .overlay_hi = 1,
                   .overlay_label = "v_y", .chains = true, .chain_max_weight = 5});
  Image img;
  view.render({.time = 42.25, .position = pos, .radius = radius, .disk_value = value, .grid = &grid, .field = field,
               .chains = links},
              img);
  const auto golden = std::filesystem::path(HOPPER_GOLDEN_DIR) / "hopper_frame.png";
  if (const char* up = std::getenv("HOPPER_UPDATE_GOLDEN"); up && std::string(up) == "1") {
    write_png(golden, img);
    GTEST_SKIP() << "golden image updated: " << golden << " (look at it)";
  }
  ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " missing (HOPPER_UPDATE_GOLDEN=1 creates it)";
  const Image want = read_png(golden).image;
  ASSERT_EQ(want.width, img.width);
  ASSERT_EQ(want.height, img.height);
  double sum = 0;
  std::size_t off = 0;
  for (std::size_t i = 0; i < img.pixels.size(); i += 4) {
    int worst = 0;
    for (int c = 0; c < 4; ++c) {
      const int d = std::abs(int(img.pixels[i + c]) - int(want.pixels[i + c]));
      sum += d;
      worst = std::max(worst, d);
    }
    off += worst > 48;
  }
  EXPECT_LT(sum / img.pixels.size(), 1.0);                       // mean |difference| per channel
  EXPECT_LT(static_cast<double>(off) / (img.pixels.size() / 4), 0.005);  // pixels clearly different
}
