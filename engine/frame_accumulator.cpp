#include "engine/frame_accumulator.h"

#include <algorithm>

namespace hopperflow::engine {

void FrameAccumulator::start(double now, std::size_t n, std::int64_t pairs_every) {
  window_start_ = now;
  frame_.position.resize(n);
  frame_.velocity.resize(n);
  frame_.collisions.assign(n, 0);
  BoxFields& f = frame_.fields;
  for (auto* v : {&f.count, &f.vx, &f.vy, &f.phi, &f.sxx, &f.sxy, &f.syx, &f.syy, &f.ncoll})
    std::fill(v->begin(), v->end(), 0.0);
  pairs_frame_ = pairs_every > 0 && index_ % pairs_every == 0;
  pairs_.clear();
  window_collisions_ = 0;
  for (double& s : whole_stress_) s = 0.0;
}

void FrameAccumulator::close_snapshot(double kinetic, double potential) {
  BoxFields& f = frame_.fields;
  const FieldGrid& g = frame_.grid;
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const std::size_t b = g.index(ix, iy);
      if (f.count[b] > 0) {
        f.vx[b] /= f.count[b];
        f.vy[b] /= f.count[b];
      }
      f.phi[b] /= g.area(ix, iy);
    }
  ke_start_ = kinetic;
  pe_start_ = potential;
}

const Frame& FrameAccumulator::finish(double now, const SceneDesc& s, const Diagnostics& counters) {
  frame_.index = index_;
  frame_.time = window_start_;
  frame_.tau = now - window_start_;
  const double tau = frame_.tau > 0 ? frame_.tau : s.tau;
  BoxFields& f = frame_.fields;
  const FieldGrid& g = frame_.grid;
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const std::size_t b = g.index(ix, iy);
      const double norm = 1.0 / (tau * g.area(ix, iy));
      f.sxx[b] *= norm;
      f.sxy[b] *= norm;
      f.syx[b] *= norm;
      f.syy[b] *= norm;
    }
  frame_.pairs.clear();
  if (pairs_frame_) pairs_.sorted(frame_.pairs);
  Diagnostics& dg = frame_.diag;
  dg = counters;
  dg.kinetic_energy = ke_start_;
  dg.potential_energy = pe_start_;
  dg.window_collisions = window_collisions_;
  const double whole = 1.0 / (tau * s.width * s.height);
  for (int k = 0; k < 4; ++k) dg.stress[k] = whole_stress_[k] * whole;
  return frame_;
}

}  // namespace hopperflow::engine
