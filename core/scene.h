#pragma once
// SceneDesc — a parsed, validated scene as plain data (pbrt style: parse into
// descriptions first, build objects second). Every member defaults to the
// paper's system (docs/model.md gives the reasons); scenes/README.md documents the TOML key of each one
// (the key is given in the comment as [table].key) with its unit.
//
// Units: small-disk diameter 1, small-disk mass 1, g = 1, time sqrt(d/g).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec2.h"

namespace hopperflow {

// One disk species: diameter and the fraction of disks that have it.
struct Species {
  double diameter = 1.0;  // [particles].diameters
  double fraction = 0.5;  // [particles].fractions (normalised by the parser)
};

enum class BaseKind {
  Hopper,  // two floor segments at y = 0 with a centred opening of width `opening`
  Closed,  // a solid floor at y = 0 (no outlet)
};

// The velocity a disk that left through the outlet re-enters with.
enum class ReinsertVelocity {
  Keep,    // its exit velocity
  Zero,    // at rest
  Column,  // the current velocity of a disk drawn at random from those in the box
};

enum class InitKind {
  Lattice,  // triangular lattice from the bottom up, random species order (dense OK)
  Random,   // random sequential placement without overlap (dilute only)
};

struct SceneDesc {
  int version = 1;                 // version (top level; must be 1)
  std::string name = "hopper";     // name

  // [particles]
  std::int64_t n = 1000;                                 // n
  // diameters, fractions. Filled element by element: GCC 12 warns
  // (-Wmaybe-uninitialized, a false positive) on an initializer list here.
  std::vector<Species> species = [] {
    std::vector<Species> v(2);
    v[0] = {1.0, 0.5};
    v[1] = {1.2, 0.5};
    return v;
  }();
  double mass_density = 1.0;  // mass = mass_density * d^2 (mass ∝ area; d = 1 -> m = 1)

  // [box]
  double width = 20.0;        // width   (x from 0 to width)
  double height = 76.5;       // height  (y from 0 to height)
  bool periodic_x = false;    // periodic_x: no side walls, x wraps
  bool periodic_y = false;    // periodic_y: no base, no lid, y wraps (no outlet)
  bool lid = true;            // lid: elastic lid at y = height

  // [hopper]
  BaseKind base = BaseKind::Hopper;  // base = "hopper" | "closed"
  double opening = 6.0;              // opening: width A of the centred outlet
  double funnel_angle = 0.0;         // funnel_angle: degrees from horizontal of the base walls (0 = flat; core/funnel.h)
  double reflect_probability = 0.5;  // reflect_probability: p of the outlet rule
  ReinsertVelocity reinsert_velocity = ReinsertVelocity::Keep;  // reinsert_velocity = "keep" | "zero" | "column"
  double insert_height = 0.0;        // insert_height: re-inserted centres at insert_height - r (0 = box.height)

  // [gravity]
  Vec2 gravity{0.0, -1.0};  // gravity = [gx, gy]

  // [collisions]
  double restitution = 0.8;            // restitution: disk–disk normal restitution μ
  double u_cut = 1e-3;                 // u_cut: below this normal speed a collision is elastic
  double wall_tangential = 0.5;        // wall_tangential: μ_wall (tangential restitution at walls)
  double wall_normal = 0.8;            // wall_normal: e_w (default = restitution)
  bool wall_normal_given = false;      // set by the parser if wall_normal was in the file

  // [init]
  InitKind init = InitKind::Lattice;   // kind = "lattice" | "random"
  double temperature = 0.01;           // temperature: granular T = <|v|^2>/2 per disk at t = 0
  double fill_height = 0.0;            // fill_height: 0 = whole box; else place below this y

  // [run]
  double duration = 1000.0;   // duration: simulated time
  double tau = 0.05;          // tau: frame window length (fields, counts)
  std::uint64_t seed = 1;     // seed
  double max_wall_seconds = 0.0;  // max_wall_seconds: 0 = no limit (watchdog)
  double stop_when_clogged = 0.0;  // stop_when_clogged: end the run after this long without an exit; 0 = never
  double neighbour_box = 0.25;  // neighbour_box: neighbour-box half-width in smallest diameters (speed only)
  // checkpoint_every: simulated time between checkpoints, rounded to whole frames; 0 = none;
  // < 0 (key absent) = kAutoCheckpointWork / n (core/checkpoint.h, checkpoint_frames).
  double checkpoint_every = -1.0;

  // [output]
  std::int64_t trajectory_every = 4;  // trajectory_every: store positions/velocities every k frames
  std::int64_t pairs_every = 1;       // pairs_every: store pair collision counts every k frames (0 = never)

  // [fields]
  double field_box = 2.0;  // box: side of the coarse-graining boxes

  // [analysis] — defaults for `hopper analyze`, stored with the run
  double discard = 500.0;     // discard: transient dropped before analysis
  double region_y0 = 35.0;    // region_y = [y0, y1]
  double region_y1 = 70.0;
  double wall_margin = 2.0;   // wall_margin: width excluded at each side wall (shear layer)

  // Provenance (not TOML keys): what was parsed and from where.
  std::string source_path;   // file the scene came from ("" if built in code)
  std::string toml_text;     // full scene text after --set overrides, stored in /parameters

  // True if disks can leave through an opening in the base (the outlet rule applies).
  bool has_outlet() const { return base == BaseKind::Hopper && opening > 0 && !periodic_y; }
};

// Largest run.neighbour_box: boxes of half-width h keep box centres at least
// d_min - 2h apart, and near h = d_min / 2 a list would hold the whole 3 x 3
// cell neighbourhood (the parser, the engine and `hopper bench` share it).
inline constexpr double kMaxNeighbourBox = 0.45;

// The nearest periodic image of a separation d in the scene's box (d itself
// along a walled direction).
inline Vec2 min_image(const SceneDesc& scene, Vec2 d) {
  if (scene.periodic_x) d.x -= scene.width * std::round(d.x / scene.width);
  if (scene.periodic_y) d.y -= scene.height * std::round(d.y / scene.height);
  return d;
}

// Mass of a disk of diameter d under `scene`: mass_density * d^2.
inline double disk_mass(const SceneDesc& scene, double d) { return scene.mass_density * d * d; }

}  // namespace hopperflow
