#include "render/plot/figure_file.h"

#include "core/xml_escape.h"

#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo.h>
#include <fmt/core.h>
#include <ft2build.h>
#include FT_FREETYPE_H
#include <png.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/error.h"
#include "render/plot/layout.h"
#include "render/plot/plot_csv.h"
#include "render/plot/plot_render.h"
#include "render/plot/rich_text.h"
#include "render/plot/surface.h"

namespace hopperflow::render::plot {
namespace {

// ---- SVG ------------------------------------------------------------------

using hopperflow::xml_escape;

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? k[v & 63] : '=';
  }
  return out;
}

// An RGBA image as PNG bytes in memory (for the SVG data URI).
std::string png_bytes(const Image& img) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Error("svg: cannot start the PNG encoder");
  }
  std::string out;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error("svg: PNG encoding of a map failed");
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), n);
      },
      nullptr);
  png_set_IHDR(png, info, img.width, img.height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 6);
  png_write_info(png, info);
  for (int y = 0; y < img.height; ++y)
    png_write_row(png, const_cast<png_bytep>(&img.pixels[static_cast<std::size_t>(y) * img.width * 4]));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

std::string num(double v) { return fmt::format("{:.2f}", v); }

std::string paint(const char* what, Color c) {
  auto ch = [](float v) { return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255)); };
  std::string s = fmt::format(" {}=\"#{:02x}{:02x}{:02x}\"", what, ch(c.r), ch(c.g), ch(c.b));
  if (c.a < 1) s += fmt::format(" {}-opacity=\"{:.3f}\"", what, c.a);
  return s;
}

std::string stroke(double width, Color c) { return paint("stroke", c) + fmt::format(" stroke-width=\"{}\"", num(width)); }

std::string points(std::span<const Vec2> pts) {
  std::string s;
  for (const auto& p : pts) s += num(p.x) + "," + num(p.y) + " ";
  if (!s.empty()) s.pop_back();
  return s;
}

class SvgSurface : public Surface {
 public:
  void line(Vec2 a, Vec2 b, double width, Color color) override {
    out += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke-linecap=\"square\"{}/>\n", num(a.x),
                       num(a.y), num(b.x), num(b.y), stroke(width, color));
  }
  void polyline(std::span<const Vec2> pts, double width, Color color, bool closed) override {
    out += fmt::format("<{} points=\"{}\" fill=\"none\" stroke-linejoin=\"miter\"{}/>\n",
                       closed ? "polygon" : "polyline", points(pts), stroke(width, color));
  }
  void polygon(std::span<const Vec2> pts, Color color) override {
    out += fmt::format("<polygon points=\"{}\"{}/>\n", points(pts), paint("fill", color));
  }
  void circle(Vec2 c, double r, Color color) override {
    out += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"{}\"{}/>\n", num(c.x), num(c.y), num(r), paint("fill", color));
  }
  void ring(Vec2 c, double r, double width, Color color) override {
    out += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"none\"{}/>\n", num(c.x), num(c.y), num(r),
                       stroke(width, color));
  }
  void rect(Vec2 p0, Vec2 p1, Color color) override {
    out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"{}/>\n", num(std::min(p0.x, p1.x)),
                       num(std::min(p0.y, p1.y)), num(std::abs(p1.x - p0.x)), num(std::abs(p1.y - p0.y)),
                       paint("fill", color));
  }
  void rect_outline(Vec2 p0, Vec2 p1, double width, Color color) override {
    out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\"{}/>\n",
                       num(std::min(p0.x, p1.x)), num(std::min(p0.y, p1.y)), num(std::abs(p1.x - p0.x)),
                       num(std::abs(p1.y - p0.y)), stroke(width, color));
  }
  void image(const Image& img, Vec2 p0, Vec2 p1) override {
    out += fmt::format(
        "<image x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" "
        "xlink:href=\"data:image/png;base64,{}\"/>\n",
        num(p0.x), num(p0.y), num(p1.x - p0.x), num(p1.y - p0.y), base64(png_bytes(img)));
  }
  void text(std::string_view utf8, double px, Vec2 o, Color color, bool vertical,
            std::span<const double> advances) override {
    // One x per character pins every glyph where the layout put it; vertical
    // text is laid out along x and turned about its origin.
    std::string rotate = vertical ? fmt::format(" transform=\"rotate(-90 {} {})\"", num(o.x), num(o.y)) : "";
    std::string xs;
    double pen = o.x;
    for (double a : advances) {
      if (!xs.empty()) xs += ' ';
      xs += num(pen);
      pen += a;
    }
    if (xs.empty()) xs = num(o.x);
    out += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\"{}{}>{}</text>\n", xs, num(o.y), num(px),
                       paint("fill", color), rotate, xml_escape(utf8));
  }
  double raster_scale() const override { return kVectorRasterScale; }

  std::string out;
};

// ---- PDF (cairo) ----------------------------------------------------------

void set_source(cairo_t* cr, Color c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

class CairoSurface : public Surface {
 public:
  explicit CairoSurface(cairo_t* cr) : cr_(cr) {
    if (FT_Init_FreeType(&ft_)) throw Error("pdf: cannot start FreeType");
    std::string file = render::Font::default_font_path().string();
    if (FT_New_Face(ft_, file.c_str(), 0, &face_)) {
      FT_Done_FreeType(ft_);
      throw Error(fmt::format("pdf: cannot load the font {}", file));
    }
    font_ = cairo_ft_font_face_create_for_ft_face(face_, 0);
    cairo_set_font_face(cr_, font_);
    cairo_font_options_t* fo = cairo_font_options_create();
    cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
    cairo_set_font_options(cr_, fo);
    cairo_font_options_destroy(fo);
  }
  ~CairoSurface() override {
    cairo_set_font_face(cr_, nullptr);
    cairo_font_face_destroy(font_);  // the face outlives cairo's last use of it (the surface is finished first)
    FT_Done_Face(face_);
    FT_Done_FreeType(ft_);
  }
  CairoSurface(const CairoSurface&) = delete;
  CairoSurface& operator=(const CairoSurface&) = delete;

  void line(Vec2 a, Vec2 b, double width, Color color) override {
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_SQUARE);
    cairo_move_to(cr_, a.x, a.y);
    cairo_line_to(cr_, b.x, b.y);
    stroke(width, color);
  }
  void polyline(std::span<const Vec2> pts, double width, Color color, bool closed) override {
    if (pts.empty()) return;
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
    trace(pts, closed);
    stroke(width, color);
  }
  void polygon(std::span<const Vec2> pts, Color color) override {
    if (pts.empty()) return;
    trace(pts, true);
    set_source(cr_, color);
    cairo_fill(cr_);
  }
  void circle(Vec2 c, double r, Color color) override {
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, c.x, c.y, r, 0, 2 * std::numbers::pi);
    set_source(cr_, color);
    cairo_fill(cr_);
  }
  void ring(Vec2 c, double r, double width, Color color) override {
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, c.x, c.y, r, 0, 2 * std::numbers::pi);
    stroke(width, color);
  }
  void rect(Vec2 p0, Vec2 p1, Color color) override {
    cairo_rectangle(cr_, std::min(p0.x, p1.x), std::min(p0.y, p1.y), std::abs(p1.x - p0.x), std::abs(p1.y - p0.y));
    set_source(cr_, color);
    cairo_fill(cr_);
  }
  void rect_outline(Vec2 p0, Vec2 p1, double width, Color color) override {
    cairo_rectangle(cr_, std::min(p0.x, p1.x), std::min(p0.y, p1.y), std::abs(p1.x - p0.x), std::abs(p1.y - p0.y));
    stroke(width, color);
  }
  void image(const Image& img, Vec2 p0, Vec2 p1) override {
    if (img.empty()) return;
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, img.width, img.height);
    cairo_surface_flush(s);
    unsigned char* data = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const Rgba8& p = img.at(x, y);
        std::uint32_t a = p[3];
        auto pre = [&](std::uint8_t v) { return (v * a + 127) / 255; };  // cairo wants premultiplied alpha
        auto* px = reinterpret_cast<std::uint32_t*>(data + y * stride) + x;
        *px = (a << 24) | (pre(p[0]) << 16) | (pre(p[1]) << 8) | pre(p[2]);
      }
    cairo_surface_mark_dirty(s);
    cairo_save(cr_);
    cairo_translate(cr_, p0.x, p0.y);
    cairo_scale(cr_, (p1.x - p0.x) / img.width, (p1.y - p0.y) / img.height);
    cairo_set_source_surface(cr_, s, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr_), CAIRO_FILTER_GOOD);
    cairo_paint(cr_);
    cairo_restore(cr_);
    cairo_surface_destroy(s);
  }
  void text(std::string_view utf8, double px, Vec2 o, Color color, bool vertical,
            std::span<const double> advances) override {
    // Glyphs at the layout's advances, each cluster mapped to its character so
    // the PDF's text extracts as written.
    std::vector<cairo_glyph_t> glyphs;
    std::vector<cairo_text_cluster_t> clusters;
    double pen = 0;
    std::size_t k = 0;
    for (std::size_t i = 0; i < utf8.size(); ++k) {
      std::size_t n = utf8_length(utf8, i);
      char32_t cp = utf8_to_u32(utf8.substr(i, n)).front();
      glyphs.push_back({FT_Get_Char_Index(face_, cp), pen, 0});
      clusters.push_back({static_cast<int>(n), 1});
      pen += k < advances.size() ? advances[k] : 0;
      i += n;
    }
    if (glyphs.empty()) return;
    cairo_save(cr_);
    cairo_set_font_size(cr_, px);
    cairo_translate(cr_, o.x, o.y);
    if (vertical) cairo_rotate(cr_, -std::numbers::pi / 2);
    set_source(cr_, color);
    cairo_show_text_glyphs(cr_, utf8.data(), static_cast<int>(utf8.size()), glyphs.data(),
                           static_cast<int>(glyphs.size()), clusters.data(), static_cast<int>(clusters.size()),
                           cairo_text_cluster_flags_t{});
    cairo_restore(cr_);
  }
  double raster_scale() const override { return kVectorRasterScale; }

 private:
  void trace(std::span<const Vec2> pts, bool closed) {
    cairo_move_to(cr_, pts[0].x, pts[0].y);
    for (std::size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr_, pts[i].x, pts[i].y);
    if (closed) cairo_close_path(cr_);
  }
  void stroke(double width, Color color) {
    cairo_set_line_width(cr_, width);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_MITER);
    set_source(cr_, color);
    cairo_stroke(cr_);
  }

  cairo_t* cr_;
  FT_Library ft_ = nullptr;
  FT_Face face_ = nullptr;
  cairo_font_face_t* font_ = nullptr;
};

std::string meta_value(const PngText& meta, const char* key) {
  auto it = meta.find(key);
  return it == meta.end() ? std::string() : it->second;
}

void write_pdf(const Figure& fig, const FigureLayout& lay, const RenderOptions& options, const FontMeasure& measure,
               const std::filesystem::path& tmp, const PngText& meta) {
  cairo_surface_t* surface = cairo_pdf_surface_create(tmp.c_str(), lay.width * kPdfPointsPerPixel,
                                                      lay.height * kPdfPointsPerPixel);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    std::string why = cairo_status_to_string(cairo_surface_status(surface));
    cairo_surface_destroy(surface);
    throw Error(fmt::format("{}: cannot create the PDF ({})", tmp.string(), why));
  }
  std::string title = meta_value(meta, "caption").empty() ? fig.name : meta_value(meta, "caption");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE, title.c_str());
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "hopperflow");
  cairo_t* cr = cairo_create(surface);
  cairo_scale(cr, kPdfPointsPerPixel, kPdfPointsPerPixel);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_status_t status;
  {
    CairoSurface paint(cr);
    paint_figure(fig, lay, options, measure, paint);
    cairo_show_page(cr);
    status = cairo_status(cr);
    cairo_surface_finish(surface);
    if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface);
  }
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw Error(fmt::format("{}: writing the PDF failed ({})", tmp.string(), cairo_status_to_string(status)));
}

}  // namespace

FileFormat parse_file_format(std::string_view name) {
  std::string n(name);
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
  if (n == "png") return FileFormat::Png;
  if (n == "svg") return FileFormat::Svg;
  if (n == "pdf") return FileFormat::Pdf;
  throw Error(fmt::format("unknown figure format '{}' (choose png, svg or pdf)", name));
}

const char* file_extension(FileFormat format) {
  switch (format) {
    case FileFormat::Png: return "png";
    case FileFormat::Svg: return "svg";
    case FileFormat::Pdf: return "pdf";
  }
  return "png";
}

std::string figure_svg(const Figure& fig, const RenderOptions& options, const PngText& meta) {
  FontMeasure measure;
  FigureLayout lay = layout_figure(fig, options, measure);
  SvgSurface svg;
  paint_figure(fig, lay, options, measure, svg);
  std::string title = meta_value(meta, "caption").empty() ? fig.name : meta_value(meta, "caption");
  std::string doc = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" version=\"1.1\" "
      "width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\">\n<title>{2}</title>\n",
      lay.width, lay.height, xml_escape(title));
  if (!meta.empty()) {
    doc += "<metadata>\n";
    for (const auto& [k, v] : meta) doc += fmt::format("  <entry key=\"{}\">{}</entry>\n", xml_escape(k), xml_escape(v));
    doc += "</metadata>\n";
  }
  // Labels keep their double spaces; DejaVu Sans is the font the layout measured.
  doc += "<g font-family=\"DejaVu Sans\" style=\"white-space:pre\" xml:space=\"preserve\">\n";
  doc += fmt::format("<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n", lay.width, lay.height);
  doc += svg.out;
  doc += "</g>\n</svg>\n";
  return doc;
}

FigureSize write_figure(const Figure& fig, const RenderOptions& options, FileFormat format,
                        const std::filesystem::path& path, const PngText& meta) {
  switch (format) {
    case FileFormat::Png: {
      Image img = render_figure(fig, options);
      write_png(path, img, meta);
      return {img.width, img.height};
    }
    case FileFormat::Svg: {
      FontMeasure measure;
      FigureLayout lay = layout_figure(fig, options, measure);
      write_text_atomic(path, figure_svg(fig, options, meta));
      return {lay.width, lay.height};
    }
    case FileFormat::Pdf: {
      FontMeasure measure;
      FigureLayout lay = layout_figure(fig, options, measure);
      write_atomically(path, [&](const std::filesystem::path& tmp) { write_pdf(fig, lay, options, measure, tmp, meta); });
      return {lay.width, lay.height};
    }
  }
  return {};
}

}  // namespace hopperflow::render::plot
