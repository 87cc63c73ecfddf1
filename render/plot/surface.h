#pragma once
// Surface — the drawing primitives a figure is made of, in pixel coordinates
// (origin top-left, y down). plot_render.cpp draws a laid-out Figure onto any
// Surface: GL through render::Canvas for PNG, an SVG document, or a cairo PDF
// page (vector_output.h), so every format shows the same picture.
#include <span>
#include <string_view>

#include "core/vec2.h"
#include "render/image.h"
#include "render/text.h"

namespace hopperflow::render::plot {

class Surface {
 public:
  virtual ~Surface() = default;
  // Segment a–b with square ends extended by width/2.
  virtual void line(Vec2 a, Vec2 b, double width, Color color) = 0;
  // Joined segments through `points` (mitred corners), closed back to the first if `closed`.
  virtual void polyline(std::span<const Vec2> points, double width, Color color, bool closed) = 0;
  // Filled simple polygon.
  virtual void polygon(std::span<const Vec2> points, Color color) = 0;
  virtual void circle(Vec2 centre, double r, Color color) = 0;
  // Ring between radii r - width/2 and r + width/2.
  virtual void ring(Vec2 centre, double r, double width, Color color) = 0;
  // Axis-aligned rectangle between corners p0 and p1, filled or outlined.
  virtual void rect(Vec2 p0, Vec2 p1, Color color) = 0;
  virtual void rect_outline(Vec2 p0, Vec2 p1, double width, Color color) = 0;
  // A raster stretched over p0–p1.
  virtual void image(const Image& img, Vec2 p0, Vec2 p1) = 0;
  // One run of plain UTF-8 text in DejaVu Sans at `px` em size, its baseline
  // starting at `origin`; `vertical` text reads upward (rotated 90° ccw).
  // `advances` holds the pen advance of each code point as the layout measured
  // it (FreeType, hinted), so vector surfaces place every glyph where the
  // layout expects it rather than by their own (unhinted) metrics.
  virtual void text(std::string_view utf8, double px, Vec2 origin, Color color, bool vertical,
                    std::span<const double> advances) = 0;
  // Pixels per layout pixel of rasters drawn onto this surface (vector
  // surfaces ask for finer map rasters so they stay sharp when zoomed).
  virtual double raster_scale() const { return 1.0; }
};

}  // namespace hopperflow::render::plot
