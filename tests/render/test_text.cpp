// Text rendering: glyph ink lands inside the measured box at the anchor, for
// plain and rotated text, on the CPU and through GL; UTF-8 symbols render.
#include <gtest/gtest.h>

#include "render/draw.h"
#include "render/text.h"

using namespace hopperflow;
using namespace hopperflow::render;

namespace {
struct Box {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  int count = 0;
};
// Bounding box of pixels whose red channel exceeds 64 on a black image.
Box ink(const Image& img) {
  Box b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y)[0] > 64) {
        b.x0 = std::min(b.x0, x);
        b.y0 = std::min(b.y0, y);
        b.x1 = std::max(b.x1, x);
        b.y1 = std::max(b.y1, y);
        ++b.count;
      }
  return b;
}
}  // namespace

TEST(Text, Utf8Decoding) {
  EXPECT_EQ(utf8_to_u32("aσ⟨₂"), (std::u32string{U'a', U'σ', U'⟨', U'₂'}));
  EXPECT_EQ(utf8_to_u32("\xff"), std::u32string{U'\ufffd'});
}

TEST(Text, MeasureIsConsistent) {
  Font font(32);
  const TextExtent one = font.measure("M");
  const TextExtent two = font.measure("MM");
  EXPECT_GT(one.width, 15);
  EXPECT_NEAR(two.width, 2 * one.width, 1e-9);
  EXPECT_NEAR(one.ascent, 0.73 * 32, 2.5);  // DejaVu cap height is 0.73 em
  EXPECT_LE(one.descent, 1);
  EXPECT_GT(font.measure("y").descent, 4);
  EXPECT_GT(font.line_height(), 32);
}

TEST(Text, CpuGlyphsLandInTheMeasuredBox) {
  Font font(24);
  Image img(300, 100, {0, 0, 0, 255});
  const std::string s = "σ_xy ⟨v⟩ λ τ";
  const TextExtent e = font.measure(s);
  draw_text(img, font, s, {40, 60}, {1, 1, 1, 1});  // baseline at y = 60, left at x = 40
  const Box b = ink(img);
  ASSERT_GT(b.count, 50);
  EXPECT_NEAR(b.x0, 40, 3);
  EXPECT_NEAR(b.x1, 40 + e.width, 4);
  EXPECT_NEAR(b.y0, 60 - e.ascent, 2);
  EXPECT_NEAR(b.y1, 60 + e.descent, 2);
}

TEST(Text, AlignmentAndRotation) {
  Font font(20);
  Image img(200, 200, {0, 0, 0, 255});
  const TextExtent e = font.measure("Height");
  draw_text(img, font, "Height", {100, 100}, {1, 1, 1, 1}, {.h = HAlign::Center, .v = VAlign::Middle, .rotated = true});
  const Box b = ink(img);
  // Rotated: tall and narrow, centred on the anchor.
  EXPECT_GT(b.y1 - b.y0, 2 * (b.x1 - b.x0));
  EXPECT_NEAR(b.y1 - b.y0 + 1, e.width, 4);
  EXPECT_NEAR(0.5 * (b.y0 + b.y1), 100, 3);
  EXPECT_NEAR(0.5 * (b.x0 + b.x1), 100, 3);
}

TEST(Text, GlTextMatchesCpuText) {
  Font font(22);
  GlContext gl(240, 80);
  Canvas c(gl);
  c.clear({0, 0, 0, 1});
  c.text(font, "t = 612.5 τ", {12, 50}, {1, 1, 1, 1});
  const Image g = c.read();
  Image cpu(240, 80, {0, 0, 0, 255});
  draw_text(cpu, font, "t = 612.5 τ", {12, 50}, {1, 1, 1, 1});
  const Box bg = ink(g), bc = ink(cpu);
  ASSERT_GT(bg.count, 50);
  EXPECT_EQ(bg.x0, bc.x0);
  EXPECT_EQ(bg.x1, bc.x1);
  EXPECT_EQ(bg.y0, bc.y0);
  EXPECT_EQ(bg.y1, bc.y1);
  EXPECT_NEAR(bg.count, bc.count, 0.05 * bc.count);
}
