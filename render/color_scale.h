#pragma once
// ColorScale — how a value becomes a colour: a named colormap over [lo, hi],
// linear or logarithmic (log10; values at or below lo take the bottom colour).
// A diverging map is used for signed fields with a range symmetric about 0.
//
//   render::ColorScale s{.colormap = "viridis", .lo = 1, .hi = 300, .log = true};
//   double t = s.position(30);          // 0.596: where 30 sits on the bar, clamped to [0, 1]
//   render::Rgb c = s.color(30);        // colormap(t)
//   std::vector<double> e = s.band_edges(12);   // contour levels spanning [lo, hi]
#include <string>
#include <vector>

#include "render/colormap.h"

namespace hopperflow::render {

struct ColorScale {
  std::string colormap = "viridis";
  double lo = 0, hi = 1;
  bool log = false;

  // Position of v on the bar in [0, 1] (clamped; NaN -> 0).
  double position(double v) const;
  Rgb color(double v) const;
  // Throws hopperflow::Error naming `what` for an empty range, a log range
  // that is not positive, or an unknown colormap.
  void check(const std::string& what) const;
  // About `count` round contour levels inside [lo, hi] (linear scales only;
  // a log scale gets 1-2-5 levels per decade).
  std::vector<double> band_edges(int count) const;
};

}  // namespace hopperflow::render
