#pragma once
// FieldGrid — the coarse-graining boxes of paper §III.A: squares of side
// `box` tiling [0, width] x [0, height] from the origin. The last column/row
// may be partial; `area(ix, iy)` is the part of the box inside the domain and
// is what densities and stresses are normalised by. Field arrays are stored
// row-major as [iy][ix] (iy = 0 at the base).
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstddef>
#include <string>

#include "core/error.h"

namespace hopperflow {

struct FieldGrid {
  double box = 2.0;
  double width = 20.0, height = 76.5;
  int nx = 10, ny = 39;

  static FieldGrid make(double box, double width, double height) {
    FieldGrid g;
    g.box = box;
    g.width = width;
    g.height = height;
    g.nx = boxes_along(width, box);
    g.ny = boxes_along(height, box);
    return g;
  }
  // ceil(length / box), at least 1; a count beyond int (or a box that is not
  // a positive finite number) is an error, never a wrapped conversion.
  static int boxes_along(double length, double box) {
    const double n = std::ceil(length / box - 1e-9);
    if (!(box > 0) || !std::isfinite(n) || n > INT_MAX)
      throw Error("fields.box = " + std::to_string(box) + " makes too many coarse-graining boxes along a side of " +
                  std::to_string(length));
    return std::max(1, static_cast<int>(n));
  }
  std::size_t size() const { return static_cast<std::size_t>(nx) * ny; }
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * nx + ix; }
  // Box containing point (x, y), clamped into the grid.
  int ix_of(double x) const { return std::clamp(static_cast<int>(std::floor(x / box)), 0, nx - 1); }
  int iy_of(double y) const { return std::clamp(static_cast<int>(std::floor(y / box)), 0, ny - 1); }
  double x_center(int ix) const { return (ix * box + std::min((ix + 1) * box, width)) / 2; }
  double y_center(int iy) const { return (iy * box + std::min((iy + 1) * box, height)) / 2; }
  double area(int ix, int iy) const {
    return (std::min((ix + 1) * box, width) - ix * box) * (std::min((iy + 1) * box, height) - iy * box);
  }
};

}  // namespace hopperflow
