#include "render/text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <unordered_map>

#include "core/error.h"

namespace hopperflow::render {

std::u32string utf8_to_u32(std::string_view s) {
  std::u32string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    int n = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xe ? 2 : (c >> 3) == 0x1e ? 3 : -1;
    if (n < 0 || i + n >= s.size() + (n == 0 ? 1 : 0)) {
      out.push_back(0xfffd);
      ++i;
      continue;
    }
    char32_t cp = n == 0 ? c : (c & (0x3f >> n));
    bool ok = true;
    for (int k = 1; k <= n; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      if ((cc >> 6) != 0x2) ok = false;
      cp = (cp << 6) | (cc & 0x3f);
    }
    out.push_back(ok ? cp : 0xfffd);
    i += ok ? n + 1 : 1;
  }
  return out;
}

namespace {

struct Glyph {
  int ax = 0, ay = 0, w = 0, h = 0;  // atlas rectangle
  int left = 0, top = 0;              // bitmap offset from the pen: x right, y up
  double advance = 0;                 // px
};

constexpr int kAtlasSize = 1024;

}  // namespace

struct Font::Impl {
  FT_Library lib = nullptr;
  FT_Face face = nullptr;
  double size = 0;
  std::unordered_map<char32_t, Glyph> glyphs;
  std::vector<std::uint8_t> atlas = std::vector<std::uint8_t>(kAtlasSize * kAtlasSize, 0);
  int atlas_h = kAtlasSize;
  int shelf_x = 1, shelf_y = 1, shelf_h = 0;  // shelf packer state
  std::uint64_t version = 1;

  const Glyph& glyph(char32_t cp) {
    if (auto it = glyphs.find(cp); it != glyphs.end()) return it->second;
    Glyph g;
    FT_UInt index = FT_Get_Char_Index(face, cp);
    if (index == 0) index = FT_Get_Char_Index(face, 0xfffd);
    if (FT_Load_Glyph(face, index, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) == 0) {
      const FT_GlyphSlot slot = face->glyph;
      const FT_Bitmap& bm = slot->bitmap;
      g.w = static_cast<int>(bm.width);
      g.h = static_cast<int>(bm.rows);
      g.left = slot->bitmap_left;
      g.top = slot->bitmap_top;
      g.advance = slot->advance.x / 64.0;
      if (g.w > 0 && g.h > 0) {
        if (shelf_x + g.w + 1 > kAtlasSize) {
          shelf_x = 1;
          shelf_y += shelf_h + 1;
          shelf_h = 0;
        }
        if (shelf_y + g.h + 1 > atlas_h) {
          // Grow the atlas downwards; old coordinates stay valid.
          atlas_h *= 2;
          atlas.resize(static_cast<std::size_t>(kAtlasSize) * atlas_h, 0);
        }
        g.ax = shelf_x;
        g.ay = shelf_y;
        for (int y = 0; y < g.h; ++y)
          for (int x = 0; x < g.w; ++x)
            atlas[static_cast<std::size_t>(g.ay + y) * kAtlasSize + g.ax + x] = bm.buffer[y * bm.pitch + x];
        shelf_x += g.w + 1;
        shelf_h = std::max(shelf_h, g.h);
        ++version;
      }
    }
    return glyphs.emplace(cp, g).first->second;
  }
};

std::filesystem::path Font::default_font_path() {
  const std::filesystem::path usual = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  std::error_code ec;
  if (std::filesystem::exists(usual, ec)) return usual;
  for (const char* root : {"/usr/share/fonts", "/usr/local/share/fonts"}) {
    if (!std::filesystem::is_directory(root, ec)) continue;
    for (auto it = std::filesystem::recursive_directory_iterator(root, ec);
         it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
      if (it->path().filename() == "DejaVuSans.ttf") return it->path();
  }
  throw Error("font: DejaVuSans.ttf not found under /usr/share/fonts (install fonts-dejavu-core)");
}

Font::Font(double pixel_size, const std::filesystem::path& file) : impl_(std::make_unique<Impl>()) {
  if (!(pixel_size >= 1 && pixel_size <= 512)) throw Error(fmt::format("font: size {} px is not in 1..512", pixel_size));
  if (FT_Init_FreeType(&impl_->lib) != 0) throw Error("font: FreeType failed to initialise");
  if (FT_New_Face(impl_->lib, file.c_str(), 0, &impl_->face) != 0) {
    FT_Done_FreeType(impl_->lib);
    impl_->lib = nullptr;
    throw Error(fmt::format("{}: cannot load font", file.string()));
  }
  FT_Set_Char_Size(impl_->face, 0, static_cast<FT_F26Dot6>(std::lround(pixel_size * 64)), 72, 72);
  impl_->size = pixel_size;
}

Font::~Font() {
  if (impl_->face) FT_Done_Face(impl_->face);
  if (impl_->lib) FT_Done_FreeType(impl_->lib);
}

double Font::pixel_size() const { return impl_->size; }
double Font::line_height() const { return impl_->face->size->metrics.height / 64.0; }
double Font::ascender() const { return impl_->face->size->metrics.ascender / 64.0; }
double Font::descender() const { return -impl_->face->size->metrics.descender / 64.0; }
const std::vector<std::uint8_t>& Font::atlas() const { return impl_->atlas; }
int Font::atlas_width() const { return kAtlasSize; }
int Font::atlas_height() const { return impl_->atlas_h; }
std::uint64_t Font::atlas_version() const { return impl_->version; }

TextExtent Font::measure(std::string_view utf8) {
  TextExtent e;
  double pen = 0;
  for (char32_t cp : utf8_to_u32(utf8)) {
    const Glyph& g = impl_->glyph(cp);
    if (g.w > 0 && g.h > 0) {
      e.ascent = std::max(e.ascent, static_cast<double>(g.top));
      e.descent = std::max(e.descent, static_cast<double>(g.h - g.top));
    }
    pen += g.advance;
  }
  e.width = pen;
  return e;
}

std::vector<GlyphQuad> Font::layout(std::string_view utf8, Vec2 anchor, TextPlacement placement) {
  const TextExtent e = measure(utf8);
  // Offset of the pen start from the anchor in the text's own frame (x along
  // the text, y down from the baseline).
  double ox = placement.h == HAlign::Left ? 0 : placement.h == HAlign::Center ? -e.width / 2 : -e.width;
  double oy = 0;
  switch (placement.v) {
    case VAlign::Baseline: oy = 0; break;
    case VAlign::Top: oy = e.ascent; break;
    case VAlign::Middle: oy = (e.ascent - e.descent) / 2; break;
    case VAlign::Bottom: oy = -e.descent; break;
  }
  ox = std::round(ox);
  oy = std::round(oy);
  const double x0 = std::round(anchor.x), y0 = std::round(anchor.y);
  // Text frame (u along text, v down) to screen: unrotated (u, v); rotated 90° CCW: (v, -u).
  auto to_screen = [&](double u, double v) -> Vec2 {
    return placement.rotated ? Vec2{x0 + v, y0 - u} : Vec2{x0 + u, y0 + v};
  };
  std::vector<GlyphQuad> quads;
  double pen = 0;
  for (char32_t cp : utf8_to_u32(utf8)) {
    const Glyph& g = impl_->glyph(cp);
    if (g.w > 0 && g.h > 0) {
      const double u0 = ox + std::round(pen) + g.left, v0 = oy - g.top;
      GlyphQuad q;
      q.corner[0] = to_screen(u0, v0);
      q.corner[1] = to_screen(u0 + g.w, v0);
      q.corner[2] = to_screen(u0 + g.w, v0 + g.h);
      q.corner[3] = to_screen(u0, v0 + g.h);
      q.ax = g.ax;
      q.ay = g.ay;
      q.aw = g.w;
      q.ah = g.h;
      quads.push_back(q);
    }
    pen += g.advance;
  }
  return quads;
}

void draw_text(Image& image, Font& font, std::string_view utf8, Vec2 anchor, Color color, TextPlacement placement) {
  const auto quads = font.layout(utf8, anchor, placement);
  const auto& atlas = font.atlas();
  const int aw = font.atlas_width();
  for (const GlyphQuad& q : quads) {
    for (int gy = 0; gy < q.ah; ++gy)
      for (int gx = 0; gx < q.aw; ++gx) {
        const float cov = atlas[static_cast<std::size_t>(q.ay + gy) * aw + q.ax + gx] / 255.0f * color.a;
        if (cov <= 0) continue;
        // Glyph pixel (gx, gy) -> screen: along corner[0]->corner[1] and corner[0]->corner[3].
        const int x = static_cast<int>(placement.rotated ? q.corner[0].x + gy : q.corner[0].x + gx);
        const int y = static_cast<int>(placement.rotated ? q.corner[0].y - gx - 1 : q.corner[0].y + gy);
        if (x < 0 || y < 0 || x >= image.width || y >= image.height) continue;
        auto& px = image.at(x, y);
        const float c[3] = {color.r, color.g, color.b};
        for (int k = 0; k < 3; ++k) px[k] = static_cast<std::uint8_t>(std::lround(px[k] + (c[k] * 255.0f - px[k]) * cov));
        px[3] = static_cast<std::uint8_t>(std::lround(px[3] + (255.0f - px[3]) * cov));
      }
  }
}

}  // namespace hopperflow::render
