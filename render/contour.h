#pragma once
// Contours of a scalar field on a regular grid of nodes: isolines (marching
// squares) and filled bands between levels. Each cell is split into four
// triangles around its centre (centre value = mean of the corners), which
// resolves the saddle ambiguity of plain marching squares and makes the
// isolines exactly the edges of the filled bands. Exact for linear fields.
// NaN nodes leave their cells empty (e.g. boxes without disks).
//
//   render::ScalarGrid g{.nx = 11, .ny = 40, .x0 = 0, .y0 = 0, .dx = 2, .dy = 2, .values = v};
//   auto lines = render::isolines(g, 0.0);                  // polylines in grid coordinates
//   std::vector<double> levels = render::nice_levels(lo, hi, 10);
//   render::Bands bands = render::filled_bands(g, levels);   // triangles, band index each
//   // band b holds values in [levels[b-1], levels[b]); band 0 is below levels[0],
//   // band levels.size() above the last level.
#include <span>
#include <vector>

#include "core/vec2.h"

namespace hopperflow::render {

struct ScalarGrid {
  int nx = 0, ny = 0;           // nodes
  double x0 = 0, y0 = 0;        // position of node (0, 0)
  double dx = 1, dy = 1;        // node spacing
  std::vector<double> values;   // nx*ny, row-major [iy][ix]
  double at(int ix, int iy) const { return values[static_cast<std::size_t>(iy) * nx + ix]; }
  Vec2 node(int ix, int iy) const { return {x0 + ix * dx, y0 + iy * dy}; }
};

struct Segment {
  Vec2 a, b;
};

// Isoline segments at `level` (unordered).
std::vector<Segment> isoline_segments(const ScalarGrid& grid, double level);
// The same joined into polylines (closed loops repeat their first point at the end).
std::vector<std::vector<Vec2>> isolines(const ScalarGrid& grid, double level);

struct Bands {
  std::vector<Vec2> vertices;  // 3 per triangle
  std::vector<int> band;       // one per triangle
};
// Filled bands between increasing `levels`. Throws hopperflow::Error if levels are not increasing.
Bands filled_bands(const ScalarGrid& grid, std::span<const double> levels);

// About `count` equally spaced levels at round values (1, 2, 2.5, 5 x 10^k) covering [lo, hi].
std::vector<double> nice_levels(double lo, double hi, int count);

}  // namespace hopperflow::render
