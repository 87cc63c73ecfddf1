#include "render/color_scale.h"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "core/error.h"
#include "render/contour.h"

namespace hopperflow::render {

double ColorScale::position(double v) const {
  if (!std::isfinite(v)) return 0;
  double t = 0;
  if (log) t = v <= lo ? 0 : (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
  else t = (v - lo) / (hi - lo);
  return std::clamp(t, 0.0, 1.0);
}

Rgb ColorScale::color(double v) const { return render::colormap(colormap)(position(v)); }

void ColorScale::check(const std::string& what) const {
  render::colormap(colormap);
  if (!(hi > lo)) throw Error(fmt::format("{}: colour range [{}, {}] is empty", what, lo, hi));
  if (log && !(lo > 0)) throw Error(fmt::format("{}: a log colour scale needs a positive range, not [{}, {}]", what, lo, hi));
}

std::vector<double> ColorScale::band_edges(int count) const {
  if (!log) {
    std::vector<double> e = nice_levels(lo, hi, count);
    if (e.empty() || e.front() > lo) e.insert(e.begin(), lo);
    if (e.back() < hi) e.push_back(hi);
    return e;
  }
  std::vector<double> e{lo};
  for (int k = static_cast<int>(std::floor(std::log10(lo))); k <= static_cast<int>(std::ceil(std::log10(hi))); ++k)
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, k);
      if (v > lo * (1 + 1e-9) && v < hi * (1 - 1e-9)) e.push_back(v);
    }
  e.push_back(hi);
  return e;
}

}  // namespace hopperflow::render
