#pragma once
// Initial state of a run: species of every disk, overlap-free positions and
// velocities at the scene's granular temperature, all from one seeded Rng.
//
//   Rng rng(scene.seed);
//   InitialState s = make_initial_state(scene, rng);   // throws Error if the disks do not fit
#include <vector>

#include "core/scene.h"
#include "core/vec2.h"
#include "engine/rng.h"

namespace hopperflow::engine {

struct InitialState {
  std::vector<int> species;  // index into SceneDesc::species
  std::vector<Vec2> position;
  std::vector<Vec2> velocity;
};

// Species: exact counts round(fraction * n) in random order. Positions:
// InitKind::Lattice — triangular lattice with spacing = largest diameter,
// filled row by row from the base (random sites over the whole box when y is
// periodic); InitKind::Random — random sequential placement (dilute systems).
// Velocities: Gaussian, centre-of-mass drift removed, rescaled so that
// <|v|^2>/2 = scene.temperature exactly (n >= 2).
InitialState make_initial_state(const SceneDesc& scene, Rng& rng);

}  // namespace hopperflow::engine
