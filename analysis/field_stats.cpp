#include "analysis/field_stats.h"

namespace hopperflow::analysis {

int field_index(Quantity q) {
  switch (q) {
    case Quantity::vx:
      return 1;
    case Quantity::vy:
      return 2;
    case Quantity::sxx:
      return 4;
    case Quantity::sxy:
      return 5;
    case Quantity::syy:
      return 7;
  }
  return 0;
}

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

namespace {

double d_dx(const FieldGrid& g, const std::vector<double>& f, int ix, int iy) {
  const int a = ix > 0 ? ix - 1 : ix, b = ix < g.nx - 1 ? ix + 1 : ix;
  return b > a ? (f[g.index(b, iy)] - f[g.index(a, iy)]) / ((b - a) * g.box) : 0.0;
}

double d_dy(const FieldGrid& g, const std::vector<double>& f, int ix, int iy) {
  const int a = iy > 0 ? iy - 1 : iy, b = iy < g.ny - 1 ? iy + 1 : iy;
  return b > a ? (f[g.index(ix, b)] - f[g.index(ix, a)]) / ((b - a) * g.box) : 0.0;
}

}  // namespace

MomentumBalance momentum_balance(const FieldMaps& maps, const Region& region, double mass_per_area, double g) {
  const FieldGrid& grid = maps.grid;
  double dxy = 0, dyx = 0, dyy = 0, phi = 0;
  for (int iy = region.iy0; iy <= region.iy1; ++iy)
    for (int ix = region.ix0; ix <= region.ix1; ++ix) {
      dxy += d_dx(grid, maps.sxy, ix, iy);
      dyx += d_dx(grid, maps.syx, ix, iy);
      dyy += d_dy(grid, maps.syy, ix, iy);
      phi += maps.phi[grid.index(ix, iy)];
    }
  const double n = region.boxes();
  MomentumBalance mb;
  mb.dx_sxy.value = dxy / n;
  mb.dx_syx.value = dyx / n;
  mb.dy_syy.value = dyy / n;
  mb.phi = phi / n;
  mb.mass_per_area = mass_per_area;
  mb.weight_density.value = mb.phi * mass_per_area * g;
  return mb;
}

}  // namespace hopperflow::analysis
