// End to end on a short real run: engine -> RunWriter -> RunReader ->
// analyze_run. Checks physical invariants, not stored numbers: steady-state
// continuity (disk flux through the region = outlet flux), the momentum
// balance supporting the weight, normalised correlations, deterministic
// repeat.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "analysis/results.h"
#include "engine/simulation.h"
#include "io/run_reader.h"
#include "io/run_writer.h"
#include "scene/scene_parser.h"

namespace hopperflow::analysis {
namespace {

namespace fs = std::filesystem;

fs::path small_real_run() {
  const fs::path base = fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  const fs::path path = base / fmt::format("hopper_analysis_e2e_{}.h5", ::getpid());
  const SceneDesc scene = scene::parse_scene_text(
      "version = 1\nname = \"e2e\"\n[particles]\nn = 80\n[box]\nwidth = 8.0\nheight = 16.0\n[hopper]\nopening = 3.0\n"
      "[run]\nduration = 16.0\ntau = 0.05\nseed = 2\n[output]\ntrajectory_every = 2\npairs_every = 1\n"
      "[analysis]\ndiscard = 4.0\nregion_y = [4.0, 12.0]\nwall_margin = 2.0\n",
      "e2e.toml");
  engine::Simulation sim(scene);
  io::RunWriter writer(path, scene, sim.radius(), sim.species());
  const auto stats = sim.run([&](const Frame& f) { writer.append(f); });
  io::RunStatus st;
  st.complete = true;
  st.frames = stats.frames;
  st.sim_time = stats.sim_time;
  st.events = stats.events;
  st.collisions = stats.collisions;
  writer.finish(st);
  return path;
}

TEST(EndToEnd, ShortRealRunObeysConservationLaws) {
  const fs::path path = small_real_run();
  io::RunReader run(path);
  AnalysisOptions o;
  o.blocks = 4;
  o.bootstrap = 50;
  const RunAnalysis r = analyze_run(run, o);
  EXPECT_EQ(r.frames, 240);
  EXPECT_EQ(r.region.rows(), 4);     // box centres 5, 7, 9, 11
  EXPECT_EQ(r.region.columns(), 2);  // x in [2, 6]
  ASSERT_TRUE(r.v_flow.available());
  EXPECT_GT(r.v_flow.value, 0.0);  // flows down
  ASSERT_TRUE(r.flux.available());
  EXPECT_GT(r.flux.value, 0.0);

  // Continuity: disks crossing a horizontal line per unit time, Σ_x n·(-v_y)·box,
  // averaged over the region rows, equals the outlet flux in steady state.
  const auto& m = r.fields;
  double J = 0;
  for (int iy = r.region.iy0; iy <= r.region.iy1; ++iy)
    for (int ix = 0; ix < m.grid.nx; ++ix) {
      const auto c = m.grid.index(ix, iy);
      J += m.count[c] * -m.vy[c] / m.grid.box;
    }
  J /= r.region.rows();
  EXPECT_NEAR(J, r.flux.value, 3 * r.flux.error + 0.3 * r.flux.value) << "region flux " << J;

  // Momentum balance: the stress gradients carry (most of) the weight.
  const auto& mb = r.momentum;
  ASSERT_TRUE(mb.weight_density.available());
  EXPECT_GT(mb.weight_density.value, 0.5 * mb.mass_per_area);  // dense: φ > 0.5
  EXPECT_LT(mb.dy_syy.value, 0.0);                             // pressure grows downwards
  const double support = -(mb.dx_sxy.value + mb.dy_syy.value);
  EXPECT_NEAR(support, mb.weight_density.value, 0.35 * mb.weight_density.value);

  for (const auto& a : r.autocorrelation) {
    EXPECT_NEAR(a.C[0], 1.0, 1e-12) << name(a.quantity);
    for (double c : a.C) EXPECT_LE(std::abs(c), 1.0 + 1e-9);
  }
  for (const auto& s : r.spatial) {
    EXPECT_NEAR(s.C[0], 1.0, 1e-12);
    for (double c : s.C) EXPECT_LE(std::abs(c), 1.0 + 1e-9);
  }
  EXPECT_EQ(r.chains.windows, r.frames);
  EXPECT_GE(r.chains.largest_ever, 2);
  EXPECT_GT(r.chains.stress_fraction.value, 0.0);
  EXPECT_LT(r.chains.stress_fraction.value, 1.0);

  // Deterministic: the same file gives bit-identical numbers.
  const RunAnalysis again = analyze_run(run, o);
  EXPECT_EQ(again.v_flow.value, r.v_flow.value);
  EXPECT_EQ(again.autocorrelation[3].C, r.autocorrelation[3].C);
  EXPECT_EQ(again.spatial[1].fixed_beta.lambda.value, r.spatial[1].fixed_beta.lambda.value);
  fs::remove(path);
}

}  // namespace
}  // namespace hopperflow::analysis
