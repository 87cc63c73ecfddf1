#pragma once
// engine::FrameAccumulator — the Frame of the current window [t, t + tau]:
// the snapshot at its start (positions, velocities, box counts, mean
// velocities, area fractions, energies) and what its collisions add (counts
// per disk and per pair, box and whole-box stresses). A window is opened with
// start() plus one add_disk() / add_waiting() per disk and close_snapshot(),
// fed by add_collision() from every disk–disk collision, and closed by finish().
//
//   FrameAccumulator acc(scene);
//   acc.start(now, n, scene.pairs_every);
//   for (i ...) acc.add_disk(i, wrapped_position, velocity, area);
//   acc.close_snapshot(kinetic, potential);
//   acc.add_collision(i, j, contact, impulse_along_dr, dr);   // per collision
//   sink(acc.finish(now, scene, counters));                   // at the tick
//   acc.next();
#include <cstdint>
#include <vector>

#include "core/frame.h"
#include "core/scene.h"
#include "engine/pair_counter.h"

namespace hopperflow::engine {

class FrameAccumulator {
 public:
  FrameAccumulator() = default;
  explicit FrameAccumulator(const SceneDesc& s) {
    frame_.grid = FieldGrid::make(s.field_box, s.width, s.height);
    frame_.fields.resize(frame_.grid.size());
  }

  // Opens the window (the current index) at `now` for n disks: every count and field zero.
  void start(double now, std::size_t n, std::int64_t pairs_every);
  // The snapshot: an active disk at position p (in the box) with velocity v and area a.
  void add_disk(std::size_t i, Vec2 p, Vec2 v, double area) {
    const FieldGrid& g = frame_.grid;
    BoxFields& f = frame_.fields;
    const std::size_t box = g.index(g.ix_of(p.x), g.iy_of(p.y));
    f.count[box] += 1;
    f.vx[box] += v.x;
    f.vy[box] += v.y;
    f.phi[box] += area;
    frame_.position[i] = p;
    frame_.velocity[i] = v;
  }
  // A disk waiting for re-insertion: parked at p, at rest, in no field.
  void add_waiting(std::size_t i, Vec2 p) {
    frame_.position[i] = p;
    frame_.velocity[i] = {0, 0};
  }
  // Box sums to means and area fractions; the energies of the snapshot.
  void close_snapshot(double kinetic, double potential);

  // A disk–disk collision of i and j with contact point c (in the box), impulse
  // `along` * dr on j, dr = r_j - r_i: its stress I^mu r^nu goes to the box of c.
  void add_collision(std::uint32_t i, std::uint32_t j, Vec2 c, double along, Vec2 dr) {
    ++window_collisions_;
    ++frame_.collisions[i];
    ++frame_.collisions[j];
    const Vec2 imp = along * dr;
    const double sxx = imp.x * dr.x, sxy = imp.x * dr.y, syx = imp.y * dr.x, syy = imp.y * dr.y;
    const FieldGrid& g = frame_.grid;
    const std::size_t box = g.index(g.ix_of(c.x), g.iy_of(c.y));
    BoxFields& f = frame_.fields;
    f.sxx[box] += sxx;
    f.sxy[box] += sxy;
    f.syx[box] += syx;
    f.syy[box] += syy;
    f.ncoll[box] += 1.0;
    whole_stress_[0] += sxx;
    whole_stress_[1] += sxy;
    whole_stress_[2] += syx;
    whole_stress_[3] += syy;
    if (pairs_frame_) pairs_.add(i, j);
  }

  // Closes the window at `now`: stresses per unit time and area, pair counts
  // sorted; `counters` gives the cumulative diagnostics at the window end.
  const Frame& finish(double now, const SceneDesc& s, const Diagnostics& counters);
  void next() { ++index_; }  // the next start() opens the following window
  void set_index(std::int64_t index) { index_ = index; }  // a run continued from a checkpoint

  std::int64_t index() const { return index_; }
  double window_start() const { return window_start_; }
  std::uint64_t window_collisions() const { return window_collisions_; }
  std::size_t bytes() const {
    return frame_.position.capacity() * 2 * sizeof(Vec2) + frame_.collisions.capacity() * sizeof(std::uint32_t) +
           pairs_.bytes() + frame_.pairs.capacity() * sizeof(PairCount);
  }

 private:
  Frame frame_;
  std::int64_t index_ = 0;
  double window_start_ = 0.0;
  bool pairs_frame_ = false;  // this window's pairs are counted (output.pairs_every)
  PairCounter pairs_;
  double whole_stress_[4] = {0, 0, 0, 0};
  std::uint64_t window_collisions_ = 0;
  double ke_start_ = 0, pe_start_ = 0;
};

}  // namespace hopperflow::engine
