#pragma once
// Frame — what the engine hands out once per window [time, time + tau].
// Plain data: io writes it, analysis and render read it back. The engine
// emits a frame at time + tau; positions/velocities are the snapshot at
// `time` (start of the window), all counts and stresses accumulate over the
// window.
#include <cstdint>
#include <vector>

#include "core/field_grid.h"
#include "core/fields.h"
#include "core/vec2.h"

namespace hopperflow {

// Number of collisions between disks i < j inside one window.
struct PairCount {
  std::uint32_t i = 0, j = 0;
  std::uint32_t count = 0;
  friend bool operator==(const PairCount&, const PairCount&) = default;
};

// Coarse-grained box fields of one window, each FieldGrid::size() long, [iy][ix].
// A collision is attributed to the box holding its contact point.
struct BoxFields {
  std::vector<double> count;  // disks whose centres are in the box at `time`
  std::vector<double> vx, vy; // mean velocity of those disks (0 where count = 0)
  std::vector<double> phi;    // area fraction at `time`: sum of their areas / box area
  std::vector<double> sxx, sxy, syx, syy;  // σ^{μν} = (1/τA) Σ I^μ r^ν, r = r_j - r_i, I on j
  std::vector<double> ncoll;  // disk–disk collisions in the window

  void resize(std::size_t n) {
    for (auto* f : {&count, &vx, &vy, &phi, &sxx, &sxy, &syx, &syy, &ncoll}) f->assign(n, 0.0);
  }
};

// The BoxFields members are the fields of core/fields.h, in its storage order
// (kFieldNames, FieldId); their names, units and signs are listed there.

// Whole-system diagnostics. Cumulative counters count from t = 0.
struct Diagnostics {
  double kinetic_energy = 0.0;          // at `time`
  double potential_energy = 0.0;        // at `time`, -Σ m g·r
  std::uint64_t events = 0;             // all executed events (cumulative)
  std::uint64_t collisions = 0;         // disk–disk collisions (cumulative)
  std::uint64_t wall_collisions = 0;    // disk–wall/floor/corner/lid collisions (cumulative)
  std::uint64_t exits = 0;              // disks removed through the outlet (cumulative)
  std::uint64_t reflections = 0;        // outlet crossings reflected with probability p (cumulative)
  std::uint64_t reinsertions = 0;       // disks re-inserted at the top (cumulative; = exits)
  std::uint64_t window_collisions = 0;  // disk–disk collisions in this window
  double stress[4] = {0, 0, 0, 0};      // whole-box collisional stress xx, xy, yx, yy over the window
};

struct Frame {
  std::int64_t index = 0;  // frame number, 0-based (H5MD step)
  double time = 0.0;       // window start
  double tau = 0.0;        // window length

  // Per disk (index = disk id, stable for the whole run; re-inserted disks keep their id).
  std::vector<Vec2> position;            // at `time`
  std::vector<Vec2> velocity;            // at `time`
  std::vector<std::uint32_t> collisions; // disk–disk collisions of each disk in the window

  std::vector<PairCount> pairs;  // pairs that collided in the window, sorted by (i, j)

  FieldGrid grid;
  BoxFields fields;
  Diagnostics diag;
};

}  // namespace hopperflow
