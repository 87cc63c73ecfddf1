#pragma once
// Colormaps: the perceptually uniform sequential maps of matplotlib (viridis,
// magma, inferno, plasma, cividis; sampled every 8th entry of the published
// 256-entry tables, linearly interpolated — within 1/255 of the full table)
// and diverging blue–white–red maps for signed fields, blue for negative:
// "coolwarm" (Moreland's perceptually uniform cool–warm; the default for
// signed fields) and "rdbu" (ColorBrewer RdBu reversed).
//
//   const auto& cmap = render::colormap("viridis");       // throws for unknown names
//   render::Rgb c = cmap(0.25);                             // t in [0, 1], clamped
//   render::Rgba8 px = cmap.rgba8(v, lo, hi);              // maps [lo, hi] -> [0, 1]
//   bool symmetric = cmap.diverging();                      // centre it at 0: range [-m, m]
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "render/image.h"

namespace hopperflow::render {

struct Rgb {
  float r = 0, g = 0, b = 0;
};

class Colormap {
 public:
  Colormap(std::string name, std::vector<Rgb> anchors, bool diverging);
  const std::string& name() const { return name_; }
  bool diverging() const { return diverging_; }
  // Colour at t in [0, 1] (clamped; NaN maps to t = 0).
  Rgb operator()(double t) const;
  // Colour of value v on the range [lo, hi] as opaque RGBA8.
  Rgba8 rgba8(double v, double lo, double hi) const;

 private:
  std::string name_;
  std::vector<Rgb> anchors_;  // equally spaced on [0, 1]
  bool diverging_;
};

// Lookup by (case-insensitive) name; throws hopperflow::Error listing the known names.
const Colormap& colormap(std::string_view name);
// Names of all colormaps, sequential ones first.
std::span<const std::string_view> colormap_names();

}  // namespace hopperflow::render
