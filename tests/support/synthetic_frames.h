#pragma once
// Synthetic scenes, frames and run files for run-file tests (no engine needed).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/frame.h"
#include "core/scene.h"
#include "io/run_writer.h"
#include "scene/scene_parser.h"

namespace hopperflow::testdata {

inline SceneDesc small_scene(const std::string& extra = "") {
  return scene::parse_scene_text(
      "version = 1\nname = \"synthetic\"\n[particles]\nn = 50\n[box]\nwidth = 10\nheight = 20\n"
      "[hopper]\nopening = 3\n[run]\nduration = 3.0\ntau = 0.1\nseed = 3\n"
      "[output]\ntrajectory_every = 4\npairs_every = 2\n[analysis]\ndiscard = 1\nregion_y = [5, 15]\n" + extra,
      "synthetic.toml");
}

// Frame k of a made-up run: every value is a known function of (k, disk, box)
// plus random noise from a seed, so a reader can be checked exactly.
inline Frame synthetic_frame(const SceneDesc& s, std::int64_t k, std::uint64_t seed = 7) {
  std::mt19937_64 rng(seed * 1000003 + static_cast<std::uint64_t>(k));
  std::uniform_real_distribution<double> u(-1, 1);
  Frame f;
  f.index = k;
  f.tau = s.tau;
  f.time = static_cast<double>(k) * s.tau;
  f.grid = FieldGrid::make(s.field_box, s.width, s.height);
  const auto n = static_cast<std::size_t>(s.n);
  f.position.resize(n);
  f.velocity.resize(n);
  f.collisions.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    f.position[i] = {s.width * (0.5 + 0.4 * u(rng)), s.height * (0.5 + 0.4 * u(rng))};
    f.velocity[i] = {u(rng), u(rng) - 0.3};
    f.collisions[i] = static_cast<std::uint32_t>(rng() % 100);
  }
  for (std::uint32_t i = 0; i + 1 < n; i += 3)
    if (rng() % 2) f.pairs.push_back({i, i + 1, static_cast<std::uint32_t>(1 + rng() % 9)});
  f.fields.resize(f.grid.size());
  for (std::size_t b = 0; b < f.grid.size(); ++b) {
    f.fields.count[b] = static_cast<double>(rng() % 7);
    f.fields.vx[b] = 0.1 * u(rng);
    f.fields.vy[b] = -0.5 + 0.1 * u(rng);
    f.fields.phi[b] = 0.8 + 0.01 * u(rng);
    f.fields.sxx[b] = 10 + u(rng);
    f.fields.sxy[b] = u(rng) / 3;
    f.fields.syx[b] = u(rng) / 7;
    f.fields.syy[b] = 20 + u(rng);
    f.fields.ncoll[b] = static_cast<double>(rng() % 500);
  }
  auto kk = static_cast<std::uint64_t>(k);
  f.diag.kinetic_energy = 100 + u(rng);
  f.diag.potential_energy = 5000 + u(rng);
  f.diag.events = 1000 * (kk + 1);
  f.diag.collisions = 800 * (kk + 1);
  f.diag.wall_collisions = 50 * (kk + 1);
  f.diag.exits = kk;
  f.diag.reflections = 2 * kk;
  f.diag.reinsertions = kk;
  f.diag.window_collisions = 800;
  for (double& x : f.diag.stress) x = u(rng);
  return f;
}

inline std::vector<double> synthetic_radius(const SceneDesc& s) {
  std::vector<double> r(static_cast<std::size_t>(s.n));
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = i % 2 ? 0.6 : 0.5;
  return r;
}
inline std::vector<int> synthetic_species(const SceneDesc& s) {
  std::vector<int> sp(static_cast<std::size_t>(s.n));
  for (std::size_t i = 0; i < sp.size(); ++i) sp[i] = static_cast<int>(i % 2);
  return sp;
}

// Writes frames [0, frames) of the synthetic run to `path` through
// io::RunWriter, then finishes it (complete, 1000 events and 800 collisions
// per frame, 1.5 s) or closes it incomplete with stop reason "test stop".
inline void write_synthetic_run(const std::filesystem::path& path, std::int64_t frames, const SceneDesc& s,
                                bool complete = true, bool force = false) {
  io::RunWriter w(path, s, synthetic_radius(s), synthetic_species(s), force);
  for (std::int64_t k = 0; k < frames; ++k) w.append(synthetic_frame(s, k));
  io::RunStatus st;
  st.frames = frames;
  st.sim_time = static_cast<double>(frames) * s.tau;
  st.events = 1000 * static_cast<std::uint64_t>(frames);
  st.collisions = 800 * static_cast<std::uint64_t>(frames);
  st.wall_seconds = 1.5;
  if (complete) {
    w.finish(st);
  } else {
    st.stop_reason = "test stop";
    w.close_incomplete(st);
  }
}

}  // namespace hopperflow::testdata
