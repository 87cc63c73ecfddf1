#pragma once
// Text — FreeType rasterisation of a TrueType font (DejaVu Sans by default)
// into a glyph atlas, text measurement and placement, UTF-8 throughout
// (σ, λ, τ, ⟨⟩, ₀₁₂ … are in DejaVu Sans). Glyphs are rendered on demand
// and cached. Two ways to draw: into an Image on the CPU (draw_text below) or
// in GL through render::Canvas::text (render/draw.h), both from layout().
//
//   render::Font font(28);                               // 28 px em size, DejaVu Sans
//   render::TextExtent e = font.measure("σ_xy / ⟨σ⟩");   // width, ascent, descent in px
//   render::draw_text(img, font, "t = 612.5", {20, 40}, {0, 0, 0, 1},
//                     {.h = render::HAlign::Left, .v = render::VAlign::Top});
//   render::draw_text(img, font, "y", {30, 300}, {0, 0, 0, 1},
//                     {.h = render::HAlign::Center, .v = render::VAlign::Bottom, .rotated = true});
//
// Positions are pixels with y down. `rotated` turns the text 90° counter-
// clockwise (reading bottom to top, as a y-axis label); alignment then refers
// to the text's own frame (h along the reading direction).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/vec2.h"
#include "render/image.h"

namespace hopperflow::render {

struct Color {
  float r = 0, g = 0, b = 0, a = 1;  // straight (not premultiplied) alpha, sRGB values in [0, 1]
};

struct TextExtent {
  double width = 0;    // advance width of the whole string, px
  double ascent = 0;   // highest ink above the baseline, px (>= 0)
  double descent = 0;  // lowest ink below the baseline, px (>= 0)
};

enum class HAlign { Left, Center, Right };
enum class VAlign { Baseline, Top, Middle, Bottom };  // Top/Bottom: ink extent; Middle: centre of the ink

struct TextPlacement {
  HAlign h = HAlign::Left;
  VAlign v = VAlign::Baseline;
  bool rotated = false;  // 90° counter-clockwise
};

// One glyph's rectangle on screen and in the atlas (atlas coordinates in
// pixels; divide by atlas width/height for texture coordinates). For rotated
// text the screen rectangle is given by its four corners.
struct GlyphQuad {
  Vec2 corner[4];       // screen: top-left, top-right, bottom-right, bottom-left of the glyph bitmap
  int ax = 0, ay = 0;   // atlas top-left
  int aw = 0, ah = 0;   // atlas size
};

// Decodes UTF-8; invalid bytes become U+FFFD.
std::u32string utf8_to_u32(std::string_view s);

class Font {
 public:
  // `pixel_size` is the em size in pixels. Throws hopperflow::Error if the font file cannot be loaded.
  explicit Font(double pixel_size, const std::filesystem::path& file = default_font_path());
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  // DejaVuSans.ttf from /usr/share/fonts (searched if not at the usual place).
  static std::filesystem::path default_font_path();

  double pixel_size() const;
  double line_height() const;  // baseline-to-baseline distance, px
  double ascender() const;     // font-wide ascent, px (> 0)
  double descender() const;    // font-wide descent, px (> 0)
  TextExtent measure(std::string_view utf8);

  // Screen quads of the glyphs of `utf8` placed at `anchor` (rounded to whole pixels so glyphs stay crisp).
  std::vector<GlyphQuad> layout(std::string_view utf8, Vec2 anchor, TextPlacement placement = {});

  // The glyph atlas: one byte of coverage per pixel. `atlas_version()` grows
  // whenever glyphs were added, so a GPU copy knows when to re-upload.
  const std::vector<std::uint8_t>& atlas() const;
  int atlas_width() const;
  int atlas_height() const;
  std::uint64_t atlas_version() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Draws text onto an image (alpha-blended glyph coverage in colour `color`).
void draw_text(Image& image, Font& font, std::string_view utf8, Vec2 anchor, Color color, TextPlacement placement = {});

}  // namespace hopperflow::render
