// Analytic scenes on the GL canvas: one disk of known centre and radius must
// cover pi r^2 pixels and have its centroid at the centre; lines and
// rectangles land where they were asked to.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "render/draw.h"
#include "render/gl_context.h"

using namespace hopperflow;
using namespace hopperflow::render;

namespace {

// Coverage of pixel (x, y) by a colour drawn on black: its red channel / 255.
struct Moments {
  double mass = 0, cx = 0, cy = 0;
};
Moments red_moments(const Image& img) {
  Moments m;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const double w = img.at(x, y)[0] / 255.0;
      m.mass += w;
      m.cx += w * (x + 0.5);
      m.cy += w * (y + 0.5);
    }
  m.cx /= m.mass;
  m.cy /= m.mass;
  return m;
}

}  // namespace

TEST(GlContext, IsLlvmpipeAndReadsBackTheClearColour) {
  GlContext gl(64, 48);
  EXPECT_NE(gl.renderer().find("llvmpipe"), std::string::npos) << gl.renderer();
  Canvas c(gl);
  c.clear({0, 0.5f, 1, 1});
  Image img = c.read();
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 48);
  EXPECT_EQ(img.at(10, 10)[0], 0);
  EXPECT_NEAR(img.at(10, 10)[1], 128, 1);
  EXPECT_EQ(img.at(10, 10)[2], 255);
  EXPECT_EQ(img.at(10, 10)[3], 255);
}

TEST(GlContext, RejectsBadSizes) {
  EXPECT_THROW(GlContext(0, 10), Error);
  EXPECT_THROW(GlContext(10, -1), Error);
}

TEST(Canvas, DiskCoverageAndCentroid) {
  GlContext gl(200, 160);
  Canvas c(gl);
  for (double r : {3.3, 7.5, 20.25, 51.0}) {
    const Vec2 centre{93.3, 71.8};
    c.clear({0, 0, 0, 1});
    c.circle(centre, r, {1, 1, 1, 1});
    const Moments m = red_moments(c.read());
    const double area = std::numbers::pi * r * r;
    EXPECT_NEAR(m.mass / area, 1.0, 0.03) << "r = " << r;
    EXPECT_NEAR(m.cx, centre.x, 0.2) << "r = " << r;
    EXPECT_NEAR(m.cy, centre.y, 0.2) << "r = " << r;  // y down: rows counted from the top
  }
}

TEST(Canvas, DiskIsAntialiased) {
  GlContext gl(64, 64);
  Canvas c(gl);
  c.clear({0, 0, 0, 1});
  c.circle({32, 32}, 20.3, {1, 1, 1, 1});
  const Image img = c.read();
  int partial = 0;
  for (int x = 0; x < 64; ++x) {
    const int v = img.at(x, 32)[0];
    partial += (v > 10 && v < 245);
  }
  EXPECT_EQ(partial, 2);  // one partly covered pixel at each edge of the centre row
  EXPECT_EQ(img.at(32, 32)[0], 255);
  EXPECT_EQ(img.at(2, 2)[0], 0);
}

TEST(Canvas, LineCoverageAndPosition) {
  GlContext gl(200, 100);
  Canvas c(gl);
  c.clear({0, 0, 0, 1});
  // Horizontal line y = 40.5, width 3, from x = 20 to 180 (square caps add 1.5 each side).
  c.line({20, 40.5}, {180, 40.5}, 3, {1, 1, 1, 1});
  Moments m = red_moments(c.read());
  EXPECT_NEAR(m.mass, (160 + 3) * 3, 0.02 * 163 * 3);
  EXPECT_NEAR(m.cx, 100, 0.2);
  EXPECT_NEAR(m.cy, 40.5, 0.2);
  // A diagonal line keeps its area.
  c.clear({0, 0, 0, 1});
  c.line({30, 20}, {150, 80}, 2, {1, 1, 1, 1});
  m = red_moments(c.read());
  const double len = std::hypot(120.0, 60.0);
  EXPECT_NEAR(m.mass, (len + 2) * 2, 0.03 * (len + 2) * 2);
  EXPECT_NEAR(m.cx, 90, 0.3);
  EXPECT_NEAR(m.cy, 50, 0.3);
}

TEST(Canvas, RectTriangleAndPainterOrder) {
  GlContext gl(100, 100);
  Canvas c(gl);
  c.clear({0, 0, 0, 1});
  c.rect({10, 20}, {30, 50}, {1, 0, 0, 1});
  c.rect({20, 20}, {40, 50}, {0, 0, 1, 0.5f});  // half-transparent blue over red and black
  c.triangle({60, 60}, {90, 60}, {60, 90}, {0, 1, 0, 1});
  const Image img = c.read();
  EXPECT_EQ(img.at(15, 30)[0], 255);
  EXPECT_NEAR(img.at(25, 30)[0], 128, 1);
  EXPECT_NEAR(img.at(25, 30)[2], 128, 1);
  EXPECT_EQ(img.at(35, 30)[0], 0);
  EXPECT_NEAR(img.at(35, 30)[2], 128, 1);
  EXPECT_EQ(img.at(9, 30)[0], 0);
  EXPECT_EQ(img.at(65, 65)[1], 255);
  EXPECT_EQ(img.at(85, 85)[1], 0);  // beyond the hypotenuse
  EXPECT_EQ(img.at(50, 50)[3], 255);
}

TEST(Canvas, MsaaContextGivesTheSameDisk) {
  GlContext gl(120, 120, {.samples = 4});
  Canvas c(gl);
  c.clear({0, 0, 0, 1});
  c.circle({60.5, 58.2}, 25, {1, 1, 1, 1});
  const Moments m = red_moments(c.read());
  EXPECT_NEAR(m.mass / (std::numbers::pi * 625), 1.0, 0.03);
  EXPECT_NEAR(m.cx, 60.5, 0.2);
  EXPECT_NEAR(m.cy, 58.2, 0.2);
}

TEST(Canvas, InterleavedTextAndShapesAllDraw) {
  // Shapes, text in two fonts and shapes again: every batch must reach the image.
  GlContext gl(200, 100);
  Canvas c(gl);
  Font a(16), b(24);
  c.clear({0, 0, 0, 1});
  c.rect({0, 0}, {20, 20}, {1, 0, 0, 1});
  c.text(a, "x", {40, 20}, {1, 0, 0, 1});
  c.rect({60, 0}, {80, 20}, {1, 0, 0, 1});
  c.text(b, "y", {100, 20}, {1, 0, 0, 1});
  c.rect({140, 0}, {160, 20}, {1, 0, 0, 1});
  const Image img = c.read();
  EXPECT_EQ(img.at(10, 10)[0], 255);
  EXPECT_EQ(img.at(70, 10)[0], 255);
  EXPECT_EQ(img.at(150, 10)[0], 255);
  int text_ink = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 30; x < 130; ++x) text_ink += (x < 60 || x >= 80) && img.at(x, y)[0] > 128;
  EXPECT_GT(text_ink, 30);
}

TEST(Canvas, EdgedDiskKeepsCoverageAndDarkensItsRim) {
  GlContext gl(100, 100);
  Canvas c(gl);
  c.clear({0, 0, 0, 1});
  c.circle_with_edge({50, 50}, 20, 3, {1, 1, 1, 1});
  const Image img = c.read();
  const Moments m = red_moments(img);
  // Coverage = pi r^2 less the darkening of the rim (0.4 of ~2 pi r * 3 px).
  const double full = std::numbers::pi * 400, rim = 2 * std::numbers::pi * 18.5 * 3;
  EXPECT_NEAR(m.mass, full - 0.4 * rim, 0.03 * full);
  EXPECT_EQ(img.at(50, 50)[0], 255);
  EXPECT_NEAR(img.at(50 + 18, 50)[0], 0.6 * 255, 3);  // inside the rim
}

TEST(GlContext, EglSurfacelessBackendDrawsTheSameDisk) {
  GlContext egl(120, 100, {.backend = GlBackend::EGL});
  EXPECT_EQ(egl.backend(), GlBackend::EGL);
  EXPECT_NE(egl.renderer().find("llvmpipe"), std::string::npos) << egl.renderer();
  Canvas ce(egl);
  ce.clear({0, 0, 0, 1});
  ce.circle({55.25, 47.5}, 21, {1, 1, 1, 1});
  const Image a = ce.read();
  GlContext os(120, 100, {.backend = GlBackend::OSMesa});
  Canvas co(os);
  co.clear({0, 0, 0, 1});
  co.circle({55.25, 47.5}, 21, {1, 1, 1, 1});
  const Image b = co.read();
  EXPECT_EQ(a.pixels, b.pixels);  // same Mesa, same shader: identical pixels
  const Moments m = red_moments(a);
  EXPECT_NEAR(m.mass / (std::numbers::pi * 441), 1.0, 0.03);
  EXPECT_NEAR(m.cx, 55.25, 0.2);
}
