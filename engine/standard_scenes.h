#pragma once
// Standard scenes built in code: shared by the engine tests, bench/ and
// `hopper bench` (so the numbers they report are for the same systems).
//
//   SceneDesc gas = hopperflow::engine::elastic_gas(1000, 0.70);
#include <cmath>

#include "core/scene.h"

namespace hopperflow::engine {

// Elastic monodisperse gas (d = 1) in a periodic square box at area fraction
// phi, no gravity, temperature 1.
inline SceneDesc elastic_gas(std::int64_t n, double phi, double duration = 10.0) {
  SceneDesc s;
  s.name = "gas";
  s.n = n;
  s.species.assign(1, Species{1.0, 1.0});
  const double side = std::sqrt(n * M_PI / 4.0 / phi);
  s.width = s.height = side;
  s.periodic_x = s.periodic_y = true;
  s.lid = false;
  s.gravity = {0, 0};
  s.restitution = 1.0;
  s.u_cut = 0.0;
  s.temperature = 1.0;
  s.duration = duration;
  s.tau = 0.5;
  s.pairs_every = 0;
  s.field_box = side / 4;
  return s;
}

// Makes every contact of `s` elastic: disks, walls (normal and tangential)
// and no u_cut, so kinetic plus potential energy is conserved.
inline void make_elastic(SceneDesc& s) {
  s.restitution = 1.0;
  s.wall_normal = 1.0;
  s.wall_normal_given = true;
  s.wall_tangential = 1.0;
  s.u_cut = 0.0;
}

// The demo's hopper (scenes/demo.toml): 300 disks in a 12 x 36 box with an
// opening of 5, for `duration` time units.
inline SceneDesc demo_hopper(double duration) {
  SceneDesc s;
  s.name = "demo";
  s.n = 300;
  s.width = 12;
  s.height = 36;
  s.opening = 5;
  s.duration = duration;
  return s;
}

// The paper's hopper (all defaults) for `duration` time units.
inline SceneDesc paper_hopper(double duration) {
  SceneDesc s;
  s.duration = duration;
  return s;
}

}  // namespace hopperflow::engine
