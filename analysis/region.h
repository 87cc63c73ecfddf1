#pragma once
// The analysis region on the box grid (paper §III.A: y in [35, 70], the
// shear layer at the side walls excluded).
#include <string_view>

#include "analysis/results.h"
#include "core/field_grid.h"

namespace hopperflow::analysis {

// Boxes whose centre has y in [y0, y1], that are whole (not cut by the
// domain edge) and lie entirely at least `wall_margin` from both side walls.
// Throws hopperflow::Error starting with `context` when that leaves fewer
// than 2 rows or 2 columns (correlations need both) or the bounds are bad.
//
//   Region r = make_region(grid, 35, 70, 2, "runs/a.h5");  // 8 columns x 18 rows
Region make_region(const FieldGrid& grid, double y0, double y1, double wall_margin, std::string_view context);

}  // namespace hopperflow::analysis
