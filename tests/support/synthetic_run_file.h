#pragma once
// A synthetic run file with known answers, written through io::RunWriter:
// AR(1) box fluctuations about known means, linear stress profiles, a fixed
// exit rate and one hand-made chain of frequent colliders.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <utility>

#include "core/frame.h"
#include "io/run_writer.h"
#include "scene/scene_parser.h"

namespace hopperflow::testdata {

struct SyntheticRun {
  std::int64_t frames = 1000;
  std::int64_t n = 50;
  double width = 20, height = 40, tau = 0.05;
  double discard = 5;
  double phi_ar = 0.9;       // AR(1) coefficient of every fluctuation
  double v0 = 0.7;           // mean downward speed
  double shear_slope = 0.3;  // σ_xy = shear_slope · (x - W/2)
  double syy_slope = 0.5;    // σ_yy = 20 + syy_slope · (H - y)
  int chain = 10;            // disks 0..chain-1 form one vertical chain
  std::int64_t trajectory_every = 4, pairs_every = 2;
  std::int64_t background_pairs = 1;  // pairs (i, i+1) of single collisions among the other disks
  double region_y0 = 10, region_y1 = 30;
  std::int64_t exits_stop = -1;  // >= 0: no exit in this window or later (a clogged hopper)
  bool reflect_only = false;      // every disk at the outlet is reflected: the counts go to reflections
};

inline SceneDesc synthetic_scene(const SyntheticRun& s) {
  return scene::parse_scene_text(
      fmt::format("version = 1\nname = \"synthetic\"\n[particles]\nn = {}\ndiameters = [1.0]\nfractions = [1.0]\n"
                  "[box]\nwidth = {}\nheight = {}\n[hopper]\nopening = 4\n[run]\nduration = {}\ntau = {}\nseed = 3\n"
                  "[output]\ntrajectory_every = {}\npairs_every = {}\n[analysis]\ndiscard = {}\nregion_y = [{}, {}]\n",
                  s.n, s.width, s.height, s.frames * s.tau, s.tau, s.trajectory_every, s.pairs_every, s.discard,
                  s.region_y0, s.region_y1),
      "synthetic.toml");
}

inline void write_synthetic_run(const std::filesystem::path& path, const SyntheticRun& s, std::uint64_t seed = 1) {
  const SceneDesc scene = synthetic_scene(s);
  const std::vector<double> radius(s.n, 0.5);
  const std::vector<int> species(s.n, 0);
  io::RunWriter writer(path, scene, radius, species);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const FieldGrid grid = FieldGrid::make(scene.field_box, s.width, s.height);
  const std::size_t cells = grid.size();
  std::vector<double> noise(5 * cells);
  for (auto& x : noise) x = n01(rng);
  const double innovation = std::sqrt(1 - s.phi_ar * s.phi_ar);
  Frame f;
  f.grid = grid;
  f.tau = s.tau;
  f.position.resize(s.n);
  f.velocity.resize(s.n);
  f.collisions.resize(s.n);
  for (std::int64_t k = 0; k < s.frames; ++k) {
    f.index = k;
    f.time = k * s.tau;
    f.fields.resize(cells);
    for (int iy = 0; iy < grid.ny; ++iy)
      for (int ix = 0; ix < grid.nx; ++ix) {
        const auto c = grid.index(ix, iy);
        const double x = grid.x_center(ix), y = grid.y_center(iy);
        f.fields.count[c] = 3;
        f.fields.phi[c] = 0.8;
        f.fields.vx[c] = 0.05 * noise[c];
        f.fields.vy[c] = -s.v0 + 0.05 * noise[cells + c];
        f.fields.sxx[c] = 10 + noise[2 * cells + c];
        f.fields.sxy[c] = s.shear_slope * (x - s.width / 2) + 0.1 * noise[3 * cells + c];
        f.fields.syx[c] = f.fields.sxy[c];
        f.fields.syy[c] = 20 + s.syy_slope * (s.height - y) + noise[4 * cells + c];
        f.fields.ncoll[c] = 100;
      }
    for (auto& x : noise) x = s.phi_ar * x + innovation * n01(rng);
    for (std::int64_t i = 0; i < s.n; ++i) {
      const bool in_chain = i < s.chain;
      f.position[i] = in_chain ? Vec2{5.0, 10.0 + i} : Vec2{15.0, 1.0 + 0.7 * i};
      f.velocity[i] = {0.0, -s.v0};
      f.collisions[i] = in_chain ? 100 : 2;
    }
    f.pairs.clear();
    for (int i = 0; i + 1 < s.chain; ++i)
      f.pairs.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i + 1), 50});
    for (std::int64_t m = 0; m < s.background_pairs && s.chain + m + 2 < s.n; ++m)
      f.pairs.push_back({static_cast<std::uint32_t>(s.chain + 1 + m), static_cast<std::uint32_t>(s.chain + 2 + m), 1});
    f.diag = {};
    const std::int64_t k_exit = s.exits_stop >= 0 ? std::min(k, s.exits_stop - 1) : k;
    f.diag.exits = static_cast<std::uint64_t>((k_exit + 1) / 2);  // one exit every two windows
    if (s.reflect_only) std::swap(f.diag.exits, f.diag.reflections);
    f.diag.reinsertions = f.diag.exits;
    f.diag.stress[0] = 1;
    f.diag.stress[3] = 5;  // compressive principal axis along y
    writer.append(f);
  }
  io::RunStatus status;
  status.complete = true;
  status.frames = s.frames;
  status.sim_time = s.frames * s.tau;
  writer.finish(status);
}

}  // namespace hopperflow::testdata
