#pragma once
// The plot description: a Figure is a row of Axes (panels); each Axes holds
// line/marker/error-bar Series or one contour Map with a colorbar. Plain
// data — layout.h places it in pixels, plot_render.h draws it, plot_csv.h
// writes exactly the plotted numbers.
//
//   plot::Figure fig{.name = "fig04_vx_autocorrelation"};
//   auto& ax = fig.panels.emplace_back();
//   ax.x = {.label = "t", .scale = plot::Scale::Log};
//   ax.y = {.label = "⟨v_x(t)v_x(0)⟩"};
//   ax.series.push_back({.label = "v_{flow} = 0.60", .x = t, .y = c, .style = plot::line_style(0)});
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/vec2.h"
#include "render/plot/ticks.h"
#include "render/text.h"

namespace hopperflow::render::plot {

using Color = render::Color;  // straight-alpha sRGB in [0, 1]

enum class Marker { None, Circle, Square, TriangleUp, Diamond, TriangleDown };
enum class Line { None, Solid, Dashed };

struct Style {
  Color color;
  Line line = Line::Solid;
  Marker marker = Marker::None;
  bool filled = true;  // filled or open markers
};

// What a series is, for the CSV "kind" column and the legend sample.
enum class SeriesKind { Data, Fit };

struct Series {
  std::string label;         // legend text (rich text); "" = not in the legend
  std::string csv_name;      // name in the CSV "series" column ("" = plain label)
  std::vector<double> x, y;  // data coordinates; non-finite points are skipped (log: ≤ 0 too)
  std::vector<double> yerr;  // empty or one symmetric error bar per point
  bool error_band = false;   // draw yerr as a translucent band along the line (dense curves), not as bars
  Style style;
  SeriesKind kind = SeriesKind::Data;
};

// A rectangle outlined on a map (e.g. the region of analysis), in data units.
struct Outline {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  std::string label;  // drawn inside the top edge ("" = none)
};

// A field on a regular grid of boxes, drawn as filled contour bands plus isolines.
struct Map {
  int nx = 0, ny = 0;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // extent of the grid in data units
  std::vector<double> values;             // ny*nx, [iy][ix], iy = 0 at y0; NaN = no data
  std::string field;                      // CSV name, e.g. "vy"
  std::string colorbar_label;             // rich text, e.g. "v_y"
  bool diverging = false;                 // signed field: diverging colormap symmetric about 0
  std::string colormap = "viridis";       // sequential colormap for ≥ 0 fields
  int levels = 12;                        // number of filled bands
  std::vector<Outline> outlines;
  std::vector<std::pair<Vec2, Vec2>> walls;  // solid segments in data units (a funnel's walls)
};

struct AxisSpec {
  std::string label;  // rich text with units
  Scale scale = Scale::Linear;
  std::optional<double> min, max;  // fixed limits; otherwise nice limits around the data
};

enum class LegendPlace { Best, TopRight, TopLeft, BottomRight, BottomLeft, Hidden };

struct Axes {
  AxisSpec x, y;
  std::vector<Series> series;
  std::optional<Map> map;  // a map fixes the limits to its extent and the aspect to 1
  std::string title;       // rich text above the plot ("" = none)
  std::string tag;         // panel letter, e.g. "(a)"
  LegendPlace legend = LegendPlace::Best;
  std::string legend_title;  // rich text heading of the legend box
};

struct Figure {
  std::string name;  // file stem, e.g. "fig04_vx_autocorrelation"
  std::string title;  // rich text centred above all panels ("" = none), e.g. the run a map shows
  std::vector<Axes> panels;
  std::vector<std::string> notes;  // free text written as CSV comment lines
};

// Size and scale of the rendered image. A figure of n map panels is
// n * map_panel_width wide; a figure of line panels is `width` wide.
struct RenderOptions {
  int width = 1200;             // px of a line-plot figure
  double font_px = 28;          // tick-label font size; other sizes scale with it
  double line_px = 3.5;         // series line width [px] (not scaled with font_px)
  double marker_px = 17;        // marker diameter [px] (not scaled with font_px)
  int map_panel_width = 600;    // px per map panel
  double aspect = 0.75;         // plot-box height / width for line plots
};

// Colour `i` of the qualitative palette used for one-curve-per-flow-rate plots
// (colour-blind safe), and a style that adds marker shape `i`.
Color palette(int i);
Style line_style(int i);
Style marker_style(int i, bool with_line = false);

}  // namespace hopperflow::render::plot
