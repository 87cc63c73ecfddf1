#include "analysis/field_stats.h"

#include <optional>

namespace hopperflow::analysis {

int field_index(Quantity q) { return static_cast<int>(field_id(q)); }

FieldAccumulator::FieldAccumulator(const FieldGrid& grid) : grid_(grid), occupied_(grid.size(), 0.0) {
  for (auto& s : sum_) s.assign(grid.size(), 0.0);
}

void FieldAccumulator::add(const FieldChunk& chunk, std::int64_t t) {
  const std::size_t n = grid_.size(), off = static_cast<std::size_t>(t) * n;
  for (std::size_t k = 0; k < sum_.size(); ++k) {
    const float* f = chunk.data[k].data() + off;
    for (std::size_t c = 0; c < n; ++c) sum_[k][c] += f[c];
  }
  const float* count = chunk.data[0].data() + off;
  for (std::size_t c = 0; c < n; ++c) occupied_[c] += count[c] > 0 ? 1.0 : 0.0;
  ++frames_;
}

FieldMaps FieldAccumulator::maps() const {
  FieldMaps m;
  m.grid = grid_;
  m.frames = frames_;
  std::vector<double>* out[] = {&m.count, &m.vx, &m.vy, &m.phi, &m.sxx, &m.sxy, &m.syx, &m.syy, &m.ncoll};
  for (std::size_t k = 0; k < sum_.size(); ++k) {
    const bool velocity = k == 1 || k == 2;
    out[k]->resize(grid_.size());
    for (std::size_t c = 0; c < grid_.size(); ++c) {
      const double n = velocity ? occupied_[c] : static_cast<double>(frames_);
      (*out[k])[c] = n > 0 ? sum_[k][c] / n : 0.0;
    }
  }
  return m;
}

bool is_wall_box(const FieldGrid& grid, int ix, int iy, double reach) {
  const double eps = 1e-9 * grid.box;
  const double left = ix * grid.box, right = (ix + 1) * grid.box;
  const double bottom = iy * grid.box, top = (iy + 1) * grid.box;
  return left < reach - eps || right > grid.width - reach + eps || bottom < reach - eps ||
         top > grid.height - reach + eps;
}

namespace {

// Finite difference of f at box (ix, iy) along (dx, dy) using only boxes off
// the wall boxes; nullopt when neither neighbour is usable.
std::optional<double> derivative(const FieldGrid& g, const std::vector<double>& f, int ix, int iy, int dx, int dy,
                                 double reach) {
  auto usable = [&](int x, int y) { return x >= 0 && y >= 0 && x < g.nx && y < g.ny && !is_wall_box(g, x, y, reach); };
  const bool lo = usable(ix - dx, iy - dy), hi = usable(ix + dx, iy + dy), mid = usable(ix, iy);
  const double a = lo ? f[g.index(ix - dx, iy - dy)] : 0, b = hi ? f[g.index(ix + dx, iy + dy)] : 0;
  const double c = f[g.index(ix, iy)];
  if (lo && hi) return (b - a) / (2 * g.box);
  if (hi && mid) return (b - c) / g.box;
  if (lo && mid) return (c - a) / g.box;
  return std::nullopt;
}

struct Mean {
  double sum = 0;
  int n = 0;
  void add(std::optional<double> v) {
    if (v) sum += *v, ++n;
  }
  double value() const { return n ? sum / n : kNaN; }
};

}  // namespace

MomentumBalance momentum_balance(const FieldMaps& maps, const Region& region, double mass_per_area, double g,
                                 double wall_reach) {
  const FieldGrid& grid = maps.grid;
  Mean dxy, dyx, dyy;
  double phi = 0;
  for (int iy = region.iy0; iy <= region.iy1; ++iy)
    for (int ix = region.ix0; ix <= region.ix1; ++ix) {
      dxy.add(derivative(grid, maps.sxy, ix, iy, 1, 0, wall_reach));
      dyx.add(derivative(grid, maps.syx, ix, iy, 1, 0, wall_reach));
      dyy.add(derivative(grid, maps.syy, ix, iy, 0, 1, wall_reach));
      phi += maps.phi[grid.index(ix, iy)];
    }
  MomentumBalance mb;
  mb.dx_sxy.value = dxy.value();
  mb.dx_syx.value = dyx.value();
  mb.dy_syy.value = dyy.value();
  mb.phi = phi / region.boxes();
  mb.mass_per_area = mass_per_area;
  mb.weight_density.value = mb.phi * mass_per_area * g;
  return mb;
}

}  // namespace hopperflow::analysis
