#pragma once
// Time averages of box fields and the momentum balance (paper Figs. 1–3),
// on plain arrays laid out like io::RunReader::read_field: [frame][iy][ix].
#include <array>
#include <cstdint>
#include <vector>

#include "analysis/results.h"
#include "core/field_grid.h"
#include "core/frame.h"

namespace hopperflow::analysis {

// Index into kFieldNames of a correlation quantity's field.
int field_index(Quantity q);

// A chunk of frames of all nine fields (data[k] is field kFieldNames[k],
// frames * grid.size() values).
struct FieldChunk {
  std::int64_t frames = 0;
  std::array<std::vector<float>, std::size(kFieldNames)> data;
};

// Sums box fields over frames. vx, vy are averaged over the frames in which
// the box held a disk (they are 0 by convention when it is empty); every
// other field over all frames.
//
//   FieldAccumulator acc(grid);
//   for (t...) acc.add(chunk, t);
//   FieldMaps maps = acc.maps();
class FieldAccumulator {
 public:
  explicit FieldAccumulator(const FieldGrid& grid);
  void add(const FieldChunk& chunk, std::int64_t frame_in_chunk);
  FieldMaps maps() const;

 private:
  FieldGrid grid_;
  std::array<std::vector<double>, std::size(kFieldNames)> sum_;
  std::vector<double> occupied_;
  std::int64_t frames_ = 0;
};

// Momentum balance of time-averaged maps over the region: finite differences
// averaged over region boxes; the weight density φ · mass_per_area · g with φ
// the region's mean area fraction. Errors are left NaN (the caller adds block
// errors).
//
// Stencils stay off wall boxes — boxes reaching within `wall_reach` (the
// largest disk diameter) of a side wall, the base or the top: a disk there
// can touch the wall, and the box stress holds only disk–disk impulses, not
// the wall's share, so |σ| there reads low. Each derivative is centred where
// both neighbours are off the wall boxes, one-sided (box and its off-wall
// neighbour) where one is not, and the box is left out of that average where
// neither is.
MomentumBalance momentum_balance(const FieldMaps& maps, const Region& region, double mass_per_area, double g,
                                 double wall_reach);

// True when box (ix, iy) reaches within `wall_reach` of a side wall, the
// base or the top of the grid (or is cut by the domain edge).
bool is_wall_box(const FieldGrid& grid, int ix, int iy, double wall_reach);

}  // namespace hopperflow::analysis
