#pragma once
// Layout of a Figure in pixels: margins reserved from measured text so tick
// labels, axis labels, colorbars and legends never overlap; tick counts
// reduced until neighbouring labels keep a gap. Pixel coordinates have the
// origin at the top-left corner, y growing downward.
//
//   FigureLayout lay = layout_figure(fig, RenderOptions{}, measure);
//   double px = lay.panels[0].x.to_px(0.5);
#include <string>
#include <string_view>
#include <vector>

#include "render/plot/figure.h"

namespace hopperflow::render::plot {

// Measured extent of text: advance width, ink ascent above and ink descent
// below the baseline, in px.
struct TextExtent {
  double width = 0, ascent = 0, descent = 0;
};

// Font metrics the layout needs (ink extents of one run of text); backed by
// FreeType in plot_render.h (FontMeasure).
class TextMeasure {
 public:
  virtual ~TextMeasure() = default;
  virtual TextExtent extent(std::string_view utf8, double px) const = 0;
};

struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
  double right() const { return x + w; }
  double bottom() const { return y + h; }
  bool overlaps(const Rect& o) const {
    return x < o.right() && o.x < right() && y < o.bottom() && o.y < bottom();
  }
  bool contains(double px, double py) const { return px >= x && px <= right() && py >= y && py <= bottom(); }
};

// Extent of rich text at base size px, sub/superscripts included.
TextExtent measure_text(const TextMeasure& m, std::string_view markup, double px);

enum class HAlign { Left, Center, Right };
enum class VAlign { Top, Middle, Baseline, Bottom };

// One placed label. (x, y) is the anchor; the renderer starts the baseline at
// (baseline_x, baseline_y) and, for vertical text, writes upward.
struct TextItem {
  std::string markup;
  double px = 0;
  bool vertical = false;  // rotated 90° counter-clockwise
  Color color{0, 0, 0, 1};
  Rect box;               // bounding box in pixels
  double baseline_x = 0, baseline_y = 0;
};
TextItem place_text(const TextMeasure& m, std::string markup, double px, double x, double y, HAlign h, VAlign v,
                    bool vertical = false);

// Data <-> pixel mapping of one axis (linear or log10).
struct AxisMap {
  Scale scale = Scale::Linear;
  double lo = 0, hi = 1;   // data limits
  double p0 = 0, p1 = 1;   // pixels of lo and hi (p1 < p0 for a y axis)
  double to_px(double v) const;
  double from_px(double p) const;
  bool in_range(double v) const;  // finite, inside [lo, hi] (with round-off slack), > 0 on log axes
};

struct LegendEntry {
  Rect sample;  // where the line/marker sample goes
  TextItem label;
  int series = 0;  // index into Axes::series
};

struct ColorbarLayout {
  Rect bar;
  AxisMap axis;           // value -> pixel along the bar (vertical)
  Ticks ticks;
  std::vector<double> edges;  // band edges, ascending (the contour levels)
};

struct PanelLayout {
  Rect plot;  // the plot box (frame)
  AxisMap x, y;
  Ticks xticks, yticks;
  double tick_px = 10;  // major tick length
  bool has_colorbar = false;
  ColorbarLayout colorbar;
  bool has_legend = false;
  Rect legend;
  std::size_t legend_hits = 0;  // data points (and line samples) under the legend
  std::vector<LegendEntry> legend_entries;
  std::vector<TextItem> texts;  // tick labels, axis labels, title, tag, colorbar labels, legend title
};

struct FigureLayout {
  int width = 0, height = 0;
  double font_px = 28;
  std::vector<PanelLayout> panels;
  std::vector<TextItem> texts;  // figure-wide text (the title)
};

// Places every element of `fig`. Throws hopperflow::Error if a panel has no
// plottable data (e.g. a log axis with no positive values).
FigureLayout layout_figure(const Figure& fig, const RenderOptions& opt, const TextMeasure& m);

// Data limits an axis would get: fixed ones if given, else nice limits around
// the series (or the map extent).
std::pair<double, double> axis_limits(const Axes& ax, bool x_axis);

// Band edges of a map: nice values covering the finite data; symmetric about 0
// for a diverging map.
std::vector<double> map_levels(const Map& map);

// Moves every placed element by (dx, dy) px (to draw a figure inside a bigger frame).
void translate_layout(FigureLayout& lay, double dx, double dy);

// Every pair of texts whose boxes overlap (all texts of the layout: panel by
// panel, then legend labels, then the figure's own); empty for a good layout.
std::vector<std::pair<std::string, std::string>> overlapping_texts(const FigureLayout& lay);

}  // namespace hopperflow::render::plot
