#pragma once
// Canvas — a small 2D drawing layer on a GlContext, in pixel coordinates with
// the origin at the top-left and y down (like Image). Shapes are antialiased
// in the fragment shader (coverage from the exact distance to the edge), so no
// multisampling is needed. Everything is batched and drawn in call order
// (painter's algorithm) at flush()/read().
//
//   render::GlContext gl(800, 600);
//   render::Canvas c(gl);
//   c.clear({1, 1, 1, 1});
//   c.circle({400, 300}, 50, {0.2f, 0.4f, 0.8f, 1});                // filled AA disk
//   c.line({10, 10}, {790, 590}, 2.5, {0, 0, 0, 1});                 // AA line, width in px
//   c.polyline(points, 1.5, {1, 0, 0, 1});
//   c.rect({100, 100}, {200, 150}, {0, 1, 0, 0.5f});                 // filled, no AA
//   c.triangle({0, 0}, {50, 0}, {0, 50}, red, green, blue);          // per-vertex colour
//   c.text(font, "σ_xy = 0.3", {20, 20}, {0, 0, 0, 1}, {.v = render::VAlign::Top});
//   render::Image img = c.read();
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "core/vec2.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/text.h"

namespace hopperflow::render {

class Canvas {
 public:
  explicit Canvas(GlContext& gl);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const;
  int height() const;

  // Drops pending shapes and fills the frame with `color`.
  void clear(Color color);
  // Filled disk of radius r (px) at centre c.
  void circle(Vec2 c, double r, Color color);
  // Filled disk whose outer `edge_width` pixels are the fill darkened to 60 %
  // (one pass: cheaper than circle() + circle_outline()).
  void circle_with_edge(Vec2 c, double r, double edge_width, Color color);
  // Ring between radii r - width/2 and r + width/2.
  void circle_outline(Vec2 c, double r, double width, Color color);
  // Segment a–b of the given width (px) with square ends extended by width/2.
  void line(Vec2 a, Vec2 b, double width, Color color);
  void polyline(std::span<const Vec2> points, double width, Color color, bool closed = false);
  // Axis-aligned filled rectangle between corners p0 and p1 (no AA; align to pixels for crisp edges).
  void rect(Vec2 p0, Vec2 p1, Color color);
  void rect_outline(Vec2 p0, Vec2 p1, double width, Color color);
  void triangle(Vec2 a, Vec2 b, Vec2 c, Color ca, Color cb, Color cc);
  void triangle(Vec2 a, Vec2 b, Vec2 c, Color color) { triangle(a, b, c, color, color, color); }
  // Triangle mesh: `indices` holds 3 vertex indices per triangle; one colour per vertex.
  void mesh(std::span<const Vec2> vertices, std::span<const Color> colors, std::span<const std::uint32_t> indices);
  // Text through the font's glyph atlas (see render/text.h for placement).
  void text(Font& font, std::string_view utf8, Vec2 anchor, Color color, TextPlacement placement = {});
  // An RGBA image stretched over the rectangle p0–p1 (linear filtering), tinted by `tint`.
  void image(const Image& img, Vec2 p0, Vec2 p1, Color tint = {1, 1, 1, 1});

  // Everything drawn from now on is cut to the rectangle p0–p1 (px; the
  // pixels it touches), until unclip() or clear(). For periodic boxes, whose
  // disks are drawn with their images across the edges.
  void clip(Vec2 p0, Vec2 p1);
  void unclip();

  // Submits all pending draw calls.
  void flush();
  // flush() + GlContext::read_pixels().
  Image read();
  void read(Image& into);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hopperflow::render
