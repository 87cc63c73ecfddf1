#pragma once
// Layout of a movie frame in pixels (no drawing): a header (run title left,
// time stamp right), one or more hopper panels side by side (title above,
// the hopper fitted with its aspect ratio, a colorbar at its right whose
// values increase upwards, a caption or legend row below) and a grid of live
// plot panels. Landscape frames put the plots right of the hoppers, portrait
// frames below them; plot panels that would be too small to read are
// dropped (last first). Every text and panel box is measured, so nothing
// overlaps at any size from 640x360 to 3840x2160.
//
//   DashboardSpec spec{.width = 1920, .height = 1080, .hopper_aspect = 3, .title = "demo", .hoppers = {...}, .plots = 4};
//   DashboardLayout lay = layout_dashboard(spec, measure);
//   lay.hoppers[0].hopper;   // where the hopper goes (px, y down)
//   lay.plots;               // rectangles of the plot panels that fit
#include <string>
#include <vector>

#include "render/color_scale.h"
#include "render/plot/layout.h"

namespace hopperflow::render {

using plot::Rect;
using plot::TextItem;

struct ColorbarSpec {
  ColorScale scale;
  std::vector<double> band_edges{};  // drawn as bands at these values (a field map); empty: continuous
  std::string label{};             // rich text with unit
};

struct HopperPanelSpec {
  std::string title{};    // rich text above the hopper
  std::string caption{};  // rich text below it
  bool chain_legend = false;  // a line sample before the caption (the chains' legend entry)
  ColorbarSpec bar{};
  bool show_bar = true;       // false: the panel shares the colorbar of the last panel that shows one
};

struct DashboardSpec {
  int width = 1920, height = 1080;
  double hopper_aspect = 3;  // scene height / width
  std::string title{};       // header, left
  std::string time_sample = "t = 0000.00  √(d/g)";  // the widest time stamp
  std::vector<HopperPanelSpec> hoppers{};
  int plots = 4;             // live plot panels wanted
};

struct ColorbarPlacement {
  Rect bar;
  bool log = false;
  double lo = 0, hi = 1;
  std::vector<double> ticks, minor;  // values
  std::vector<TextItem> tick_labels;
  TextItem label;
  double to_y(double v) const;  // value -> pixel row (increasing values go up)
};

struct HopperPanelPlacement {
  Rect panel;       // everything of this panel
  Rect hopper;      // the hopper itself (aspect kept)
  TextItem title, caption;
  Rect chain_sample;  // where the chain legend's line sample goes (w = 0: none)
  bool has_bar = true;
  ColorbarPlacement bar;
};

struct DashboardLayout {
  int width = 0, height = 0;
  double font_px = 16;        // tick-label size; other sizes scale with it
  double plot_font_px = 13;   // tick-label size inside plot panels
  bool landscape = true;
  TextItem title;
  Rect time_box;              // the time stamp is drawn right-aligned in here
  double time_px = 20;
  std::vector<HopperPanelPlacement> hoppers;
  std::vector<Rect> plots;

  // Every text and panel box that must not overlap another (plot panels
  // as whole boxes), with a name for test messages.
  std::vector<std::pair<std::string, Rect>> boxes() const;
};

DashboardLayout layout_dashboard(const DashboardSpec& spec, const plot::TextMeasure& measure);

// Ticks of a colorbar: 1-2-5 steps on a linear scale; on a log scale majors
// at the decades inside the range (plus 2 and 5 mantissas when fewer than
// two decades fall inside), minors at the other mantissas.
void colorbar_ticks(const ColorScale& s, double length_px, double font_px, std::vector<double>& major,
                    std::vector<double>& minor, std::vector<std::string>& labels);

}  // namespace hopperflow::render
