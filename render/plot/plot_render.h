#pragma once
// Draws a laid-out Figure off-screen (OSMesa through render::Canvas) into an
// Image: white background, frames, inward ticks, series (lines, markers,
// error bars) clipped to the plot box, contour maps with colorbars, legends
// and FreeType text.
//
//   render::Image img = plot::render_figure(fig, plot::RenderOptions{.width = 1200});
//   render::write_png("figs/fig04.png", img);
#include <memory>

#include "render/draw.h"
#include "render/image.h"
#include "render/plot/figure.h"
#include "render/plot/layout.h"

namespace hopperflow::render::plot {

// FreeType metrics of DejaVu Sans for the layout (fonts cached per size).
class FontMeasure : public TextMeasure {
 public:
  FontMeasure();
  ~FontMeasure() override;
  TextExtent extent(std::string_view utf8, double px) const override;
  render::Font& font(double px) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class Surface;

// Draws a laid-out figure onto `canvas` without clearing it (what
// render_figure does in a context of its own): for plot panels inside a
// bigger frame, e.g. the live panels of a movie (layout moved there with
// translate_layout).
void draw_figure(Canvas& canvas, const Figure& fig, const FigureLayout& lay, const RenderOptions& options,
                 const FontMeasure& measure);
// One placed rich-text label.
void draw_text(Canvas& canvas, const FontMeasure& measure, const TextItem& text);

// Lays out and renders `fig`. Throws hopperflow::Error if the figure has
// nothing to plot or no GL context can be made.
Image render_figure(const Figure& fig, const RenderOptions& options);

// Draws an already laid-out `fig` onto any surface (surface.h): what
// render_figure does on GL, and the vector formats on theirs.
void paint_figure(const Figure& fig, const FigureLayout& lay, const RenderOptions& options, const FontMeasure& measure,
                  Surface& surface);

}  // namespace hopperflow::render::plot
