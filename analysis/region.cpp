#include "analysis/region.h"

#include <fmt/core.h>

#include <cmath>

#include "core/error.h"

namespace hopperflow::analysis {

Region make_region(const FieldGrid& grid, double y0, double y1, double wall_margin, std::string_view context) {
  auto fail = [&](std::string_view what) {
    throw Error(
        fmt::format("{}: analysis region y in [{:g}, {:g}] with wall margin {:g} {} (grid: {} x {} boxes "
                    "of side {:g} over {:g} x {:g}); change --region-y / --wall-margin",
                    context, y0, y1, wall_margin, what, grid.nx, grid.ny, grid.box, grid.width, grid.height));
  };
  if (!(y1 > y0) || !std::isfinite(y0) || !std::isfinite(y1)) fail("is empty (need y0 < y1)");
  if (!(wall_margin >= 0)) fail("has a negative wall margin");
  Region r;
  r.y0 = y0;
  r.y1 = y1;
  r.wall_margin = wall_margin;
  const double eps = 1e-9 * grid.box;
  r.iy0 = grid.ny;
  r.iy1 = -1;
  for (int iy = 0; iy < grid.ny; ++iy) {
    const double yc = grid.y_center(iy);
    if ((iy + 1) * grid.box > grid.height + eps) continue;  // cut row
    if (yc >= y0 - eps && yc <= y1 + eps) {
      r.iy0 = std::min(r.iy0, iy);
      r.iy1 = std::max(r.iy1, iy);
    }
  }
  r.ix0 = grid.nx;
  r.ix1 = -1;
  for (int ix = 0; ix < grid.nx; ++ix) {
    const double left = ix * grid.box, right = (ix + 1) * grid.box;
    if (right > grid.width + eps) continue;  // cut column
    if (left >= wall_margin - eps && right <= grid.width - wall_margin + eps) {
      r.ix0 = std::min(r.ix0, ix);
      r.ix1 = std::max(r.ix1, ix);
    }
  }
  if (r.rows() < 2) fail(fmt::format("covers {} whole box rows, need at least 2", std::max(0, r.rows())));
  if (r.columns() < 2) fail(fmt::format("covers {} whole box columns, need at least 2", std::max(0, r.columns())));
  return r;
}

}  // namespace hopperflow::analysis
