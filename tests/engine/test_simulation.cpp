// Physics regression tests of engine::Simulation (default suite, seconds each).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/funnel.h"
#include "engine/simulation.h"
#include "engine/standard_scenes.h"

using namespace hopperflow;
using namespace hopperflow::engine;

namespace {

// Largest overlap sigma - |r_ij| among the frame's disks, brute force (walls ignored).
double frame_overlap(const Frame& f, const std::vector<double>& radius, const SceneDesc& s) {
  double worst = -1e300;
  for (std::size_t i = 0; i < f.position.size(); ++i)
    for (std::size_t j = i + 1; j < f.position.size(); ++j) {
      Vec2 d = f.position[j] - f.position[i];
      if (s.periodic_x) d.x -= s.width * std::round(d.x / s.width);
      if (s.periodic_y) d.y -= s.height * std::round(d.y / s.height);
      worst = std::max(worst, radius[i] + radius[j] - norm(d));
    }
  return worst;
}

double kinetic(const Simulation& sim) { return sim.diagnostics().kinetic_energy; }

// Paper hopper box with n monodisperse (d = 1) disks at rest.
SceneDesc small_disks(std::int64_t n, double duration, double tau) {
  SceneDesc s;
  s.n = n;
  s.species = {{1.0, 1.0}};
  s.temperature = 0;
  s.duration = duration;
  s.tau = tau;
  return s;
}

// Runs sim in steps of dt (t: the time reached, updated) until it has made
// `collisions` collisions in all; returns the worst overlap seen after a step.
double run_to_collisions(Simulation& sim, std::uint64_t collisions, double dt, double& t) {
  double worst = -1;
  while (sim.diagnostics().collisions < collisions) {
    sim.run_until(t += dt, {});
    worst = std::max(worst, sim.max_overlap());
  }
  return worst;
}

}  // namespace

TEST(Simulation, ElasticGasConservesEnergyAndMomentum) {
  // N = 3000 at 0.70 puts half the lattice sites exactly on cell boundaries
  // and some at x = L - ulp (a regression: such disks once got the wrong cell).
  SceneDesc s = elastic_gas(3000, 0.70, 1e9);
  Simulation sim(s);
  const double e0 = kinetic(sim);
  double t = 0;
  const double worst = run_to_collisions(sim, 1'000'000, 0.5, t);
  EXPECT_LT(worst, 1e-9);
  const double e1 = kinetic(sim);
  EXPECT_LT(std::abs(e1 - e0) / e0, 1e-11) << "e0 " << e0 << " e1 " << e1;
  EXPECT_GT(sim.diagnostics().collisions, 1'000'000u);
  EXPECT_LT(sim.max_overlap(), 1e-9);
}

// From 512 disks on the event queue keeps only the near future in its heap
// (horizon mode: time buckets behind it; ~32 keys in the heap below 2^13
// disks, ~1024 from there on). An elastic gas must still conserve energy
// without overlaps, and a clone taken mid-run, with its buckets half full,
// must continue bit for bit like the original.
TEST(Simulation, GasesWithTheHorizonQueueConserveEnergyAndCloneExactly) {
  for (const std::int64_t n : {1000, 20000}) {
    SCOPED_TRACE(n);
    SceneDesc s = elastic_gas(n, 0.70, 1e9);
    Simulation sim(s);
    const double e0 = kinetic(sim);
    double t = 0;
    const double dt = n < 10000 ? 2.0 : 0.1;
    double worst = run_to_collisions(sim, 600'000, dt, t);
    Simulation copy = sim.clone();
    const double t_clone = t;
    worst = std::max(worst, run_to_collisions(sim, 1'500'000, dt, t));
    EXPECT_LT(worst, 1e-9);
    const double e1 = kinetic(sim);
    EXPECT_LT(std::abs(e1 - e0) / e0, 1e-11) << "e0 " << e0 << " e1 " << e1;
    copy.run_until(t, {});
    EXPECT_GT(t, t_clone);
    EXPECT_EQ(copy.diagnostics().collisions, sim.diagnostics().collisions);
    EXPECT_EQ(kinetic(copy), e1);
  }
}

TEST(Simulation, ElasticClosedBoxUnderGravityConservesTotalEnergy) {
  SceneDesc s;
  s.n = 300;
  s.width = 20;
  s.height = 40;
  s.base = BaseKind::Closed;
  make_elastic(s);
  s.temperature = 2.0;
  s.duration = 1e9;
  s.pairs_every = 0;
  Simulation sim(s);
  const Diagnostics d0 = sim.diagnostics();
  std::uint64_t events = 0;
  double t = 0;
  while (events < 1'000'000) events += sim.run_until(t += 2.0, {}).events;
  const Diagnostics d1 = sim.diagnostics();
  const double e0 = d0.kinetic_energy + d0.potential_energy, e1 = d1.kinetic_energy + d1.potential_energy;
  EXPECT_LT(std::abs(e1 - e0) / e0, 1e-9) << e0 << " -> " << e1;
  EXPECT_GT(d1.wall_collisions, 1000u);
  EXPECT_LT(sim.max_overlap(), 1e-9);
}

TEST(Simulation, DenseHopperHasNoOverlapsAndConservesDisks) {
  SceneDesc s = paper_hopper(1e9);
  Simulation sim(s);
  std::int64_t frames = 0;
  double worst = -1.0;
  const auto sink = [&](const Frame& f) {
    ++frames;
    ASSERT_EQ(f.position.size(), static_cast<std::size_t>(s.n));
    if (frames % 20 == 0) worst = std::max(worst, frame_overlap(f, sim.radius(), s));
    for (const Vec2& p : f.position) {
      ASSERT_GE(p.x, 0.0);
      ASSERT_LE(p.x, s.width);
      ASSERT_GE(p.y, -1e-9);
      ASSERT_LE(p.y, s.height);
    }
  };
  std::uint64_t events = 0;
  double t = 0;
  while (events < 2'500'000) events += sim.run_until(t += 0.5, sink).events;
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(sim.max_overlap(), 1e-9);
  const Diagnostics d = sim.diagnostics();
  EXPECT_GT(d.exits, 10u);
  EXPECT_GT(d.reflections, 10u);
  EXPECT_EQ(d.exits, d.reinsertions);  // nothing pending in a dilute top region
  EXPECT_GT(d.wall_collisions, 1000u);
}

TEST(Simulation, FramesAreConsistent) {
  SceneDesc s = paper_hopper(3.0);
  s.pairs_every = 2;
  Simulation sim(s);
  std::int64_t n = 0;
  sim.run([&](const Frame& f) {
    EXPECT_EQ(f.index, n);
    EXPECT_NEAR(f.time, n * s.tau, 1e-12);
    EXPECT_NEAR(f.tau, s.tau, 1e-12);
    double ncoll = 0, count = 0;
    for (std::size_t b = 0; b < f.grid.size(); ++b) {
      ncoll += f.fields.ncoll[b];
      count += f.fields.count[b];
      // frictionless: I is along r, so the stress is symmetric
      EXPECT_NEAR(f.fields.sxy[b], f.fields.syx[b], 1e-9 * (1 + std::abs(f.fields.sxy[b])));
      EXPECT_GE(f.fields.sxx[b], 0.0);
      EXPECT_GE(f.fields.syy[b], 0.0);
    }
    EXPECT_EQ(ncoll, static_cast<double>(f.diag.window_collisions));
    EXPECT_EQ(count, static_cast<double>(s.n));
    std::uint64_t per_disk = 0;
    for (auto c : f.collisions) per_disk += c;
    EXPECT_EQ(per_disk, 2 * f.diag.window_collisions);
    if (n % 2 == 0) {
      std::uint64_t pairs = 0;
      for (std::size_t k = 0; k < f.pairs.size(); ++k) {
        pairs += f.pairs[k].count;
        EXPECT_LT(f.pairs[k].i, f.pairs[k].j);
        if (k > 0) {
          EXPECT_TRUE(f.pairs[k - 1].i < f.pairs[k].i ||
                      (f.pairs[k - 1].i == f.pairs[k].i && f.pairs[k - 1].j < f.pairs[k].j));
        }
      }
      EXPECT_EQ(pairs, f.diag.window_collisions);
    } else {
      EXPECT_TRUE(f.pairs.empty());
    }
    ++n;
  });
  EXPECT_EQ(n, 60);
}

TEST(Simulation, FreeFallFollowsParabolaAndHitsFloorOnTime) {
  SceneDesc s = small_disks(1, 20, 0.25);
  s.base = BaseKind::Closed;
  Simulation sim(s);
  const Vec2 p0{7.0, 50.0}, v0{0.3, 0.5};
  sim.set_state({p0}, {v0});
  const double h = p0.y - 0.5;                        // centre height above contact
  const double t_hit = v0.y + std::sqrt(v0.y * v0.y + 2 * h);  // g = 1
  std::vector<Frame> frames;
  sim.run_until(t_hit - 1e-9, [&](const Frame& f) { frames.push_back(f); });
  EXPECT_EQ(sim.diagnostics().wall_collisions, 0u);
  for (const Frame& f : frames) {
    const double t = f.time;
    EXPECT_NEAR(f.position[0].x, p0.x + v0.x * t, 1e-12);
    EXPECT_NEAR(f.position[0].y, p0.y + v0.y * t - 0.5 * t * t, 1e-11);
    EXPECT_NEAR(f.velocity[0].y, v0.y - t, 1e-12);
  }
  sim.run_until(t_hit + 1e-9, {});
  EXPECT_EQ(sim.diagnostics().wall_collisions, 1u);
}

TEST(Simulation, DiskBouncesOffOpeningCornerByTheWallRule) {
  // One disk falls onto the left corner of the opening (7, 0) with horizontal
  // offset 0.3: contact at centre height 0.4, normal (0.6, 0.8).
  SceneDesc s = small_disks(1, 20, 0.01);
  Simulation sim(s);
  const double x0 = 7.3, y0 = 5.0;
  sim.set_state({{x0, y0}}, {{0.0, 0.0}});
  const double t_hit = std::sqrt(2 * (y0 - 0.4));
  sim.run_until(t_hit - 1e-9, {});
  EXPECT_EQ(sim.diagnostics().wall_collisions, 0u);
  Frame after;
  bool got = false;
  sim.run_until(t_hit + 0.05, [&](const Frame& f) {
    if (!got && f.time > t_hit) {
      after = f;
      got = true;
    }
  });
  ASSERT_TRUE(got);
  EXPECT_EQ(sim.diagnostics().wall_collisions, 1u);
  const Vec2 n{0.6, 0.8}, v{0.0, -t_hit};
  const double vn = dot(v, n);
  const Vec2 vt = v - vn * n;
  const Vec2 v_out = s.wall_tangential * vt + (-s.wall_normal * vn) * n;  // e_w = mu = 0.8 here
  const double dt = after.time - t_hit;
  EXPECT_NEAR(after.velocity[0].x, v_out.x, 1e-9);
  EXPECT_NEAR(after.velocity[0].y, v_out.y - dt, 1e-9);
  EXPECT_NEAR(after.position[0].x, x0 + v_out.x * dt, 1e-9);
  EXPECT_NEAR(after.position[0].y, 0.4 + v_out.y * dt - 0.5 * dt * dt, 1e-9);
}

TEST(Simulation, DiskFallsOntoFunnelWallOnTimeAndBouncesByTheWallRule) {
  // The paper's box with a 30-degree funnel: the left wall rises from the
  // corner (7, 0) with inward normal n = (sin 30, cos 30). A disk at rest
  // with its centre 2 above the wall's line falls straight down: the gap to
  // the line, n.(p - c) - r, shrinks like cos 30 t^2 / 2.
  SceneDesc s = small_disks(1, 20, 0.01);
  s.funnel_angle = 30;
  const FunnelWall w = funnel_walls(s)[0];
  EXPECT_NEAR(funnel_height(s), 7 * std::tan(M_PI / 6), 1e-12);
  Simulation sim(s);
  const Vec2 foot = w.corner + 4.0 * w.along;            // a point on the wall, 4 up from the corner
  const Vec2 p0 = foot + (0.5 + 2.0) * w.normal;         // centre 2 above contact distance
  sim.set_state({p0}, {{0.0, 0.0}});
  const double t_hit = std::sqrt(2 * 2.0 / w.normal.y);  // n.g = -cos 30
  sim.run_until(t_hit - 1e-9, {});
  EXPECT_EQ(sim.diagnostics().wall_collisions, 0u);
  Frame after;
  bool got = false;
  sim.run_until(t_hit + 0.05, [&](const Frame& f) {
    if (!got && f.time > t_hit) after = f, got = true;
  });
  ASSERT_TRUE(got);
  EXPECT_EQ(sim.diagnostics().wall_collisions, 1u);
  const Vec2 v{0.0, -t_hit};
  const double vn = dot(v, w.normal);
  const Vec2 v_out = s.wall_tangential * (v - vn * w.normal) + (-s.wall_normal * vn) * w.normal;
  const double dt = after.time - t_hit;
  const Vec2 hit{p0.x, p0.y - 0.5 * t_hit * t_hit};
  EXPECT_NEAR(after.velocity[0].x, v_out.x, 1e-9);
  EXPECT_NEAR(after.velocity[0].y, v_out.y - dt, 1e-9);
  EXPECT_NEAR(after.position[0].x, hit.x + v_out.x * dt, 1e-9);
  EXPECT_NEAR(after.position[0].y, hit.y + v_out.y * dt - 0.5 * dt * dt, 1e-9);
  EXPECT_NEAR(wall_clearance(w, hit), 0.5, 1e-12);  // the contact was on the wall, at distance r

  // The wall ends at the corner: a disk falling 0.55 to the right of it (the
  // corner point out of reach) passes the line of the wall extended over the
  // opening and leaves through the outlet with no wall contact.
  s.reflect_probability = 0.0;
  Simulation past(s);
  past.set_state({{w.corner.x + 0.55, 3.0}}, {{0.0, 0.0}});
  past.run_until(std::sqrt(2 * 3.0) + 1e-9, {});
  EXPECT_EQ(past.diagnostics().wall_collisions, 0u);
  EXPECT_EQ(past.diagnostics().exits, 1u);
}

TEST(Simulation, FunnelHopperFlowsWithoutOverlapsOrWallPenetration) {
  // Dense flow through 45-degree funnel walls: no disk-disk overlap, no disk
  // centre ever closer than its radius to a wall segment, every disk kept;
  // and elastic walls and disks with a closed lid conserve energy.
  SceneDesc s = paper_hopper(1e9);
  s.funnel_angle = 45;
  s.n = 800;
  Simulation sim(s);
  double worst = -1.0, closest = 1e300;
  std::int64_t frames = 0;
  const auto sink = [&](const Frame& f) {
    ++frames;
    ASSERT_EQ(f.position.size(), static_cast<std::size_t>(s.n));
    if (frames % 20 == 0) worst = std::max(worst, frame_overlap(f, sim.radius(), s));
    for (std::size_t i = 0; i < f.position.size(); ++i)
      closest = std::min(closest, funnel_clearance(s, f.position[i]) - sim.radius()[i]);
  };
  std::uint64_t events = 0;
  double t = 0;
  while (events < 2'000'000) events += sim.run_until(t += 0.5, sink).events;
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(sim.max_overlap(), 1e-9);
  EXPECT_GT(closest, -1e-9);
  const Diagnostics d = sim.diagnostics();
  EXPECT_GT(d.exits, 10u);
  EXPECT_EQ(d.exits, d.reinsertions);
  EXPECT_GT(d.wall_collisions, 1000u);

  SceneDesc e = paper_hopper(1e9);  // elastic, closed funnel: total energy is conserved
  e.funnel_angle = 60;
  e.n = 300;
  e.reflect_probability = 1.0;  // every outlet crossing reflects: nothing leaves
  make_elastic(e);
  e.temperature = 2.0;
  Simulation el(e);
  const Diagnostics d0 = el.diagnostics();
  el.run_until(40.0, {});
  const Diagnostics d1 = el.diagnostics();
  EXPECT_GT(d1.wall_collisions, 1000u);
  EXPECT_EQ(d1.exits, 0u);
  const double e0 = d0.kinetic_energy + d0.potential_energy, e1 = d1.kinetic_energy + d1.potential_energy;
  EXPECT_NEAR(e1 / e0, 1.0, 1e-9) << e0 << " " << e1;
}

// A funnel ends at the side walls: a scene built in code without them is refused by the scene rules
// the engine applies (scene::validate), with the parser's message.
TEST(Simulation, FunnelWithoutSideWallsIsRefused) {
  SceneDesc s = paper_hopper(1.0);
  s.funnel_angle = 30;
  s.periodic_x = true;
  try {
    Simulation sim(s);
    ADD_FAILURE() << "a funnel between periodic x edges was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("hopper.funnel_angle = 30 needs side walls (box.periodic_x = false)"),
              std::string::npos)
        << e.what();
  }
}

// The neighbour-box half-width only trades list length against rebuilds: a
// collision missed by too small or too large a box would move disks by O(1).
// From the same start the trajectories agree to round-off growth (~1e-11
// after 26 collisions per disk in the gas; the counts are the same).
TEST(Simulation, NeighbourBoxSizeDoesNotChangeTrajectories) {
  auto run = [](SceneDesc s, double box, Frame& mid, std::uint64_t& collisions) {
    s.neighbour_box = box;
    s.tau = s.duration / 2;
    Simulation sim(s);
    int k = 0;
    sim.run([&](const Frame& f) {
      if (k++ == 1) mid = f;  // positions at duration / 2
    });
    collisions = sim.diagnostics().collisions;
  };
  auto max_distance = [](const Frame& a, const Frame& b) {
    double worst = 0;
    for (std::size_t i = 0; i < a.position.size(); ++i) worst = std::max(worst, norm(a.position[i] - b.position[i]));
    return worst;
  };
  for (const SceneDesc& scene : {elastic_gas(400, 0.70, 1.6), paper_hopper(0.8)}) {
    Frame ref, other;
    std::uint64_t ref_collisions = 0, collisions = 0;
    run(scene, 0.1, ref, ref_collisions);
    ASSERT_EQ(ref.index, 1);
    for (double box : {0.25, 0.35, 0.45}) {
      run(scene, box, other, collisions);
      EXPECT_LT(max_distance(ref, other), 1e-9) << scene.name << ", neighbour_box " << box;
      if (scene.restitution == 1.0) {  // inelastic counts differ at u_cut thresholds by round-off
        EXPECT_EQ(collisions, ref_collisions) << "neighbour_box " << box;
      }
    }
  }
  SceneDesc bad = elastic_gas(100, 0.5, 1.0);
  bad.neighbour_box = 0.5;
  EXPECT_THROW(Simulation{bad}, Error);
}

TEST(Simulation, SameSeedGivesBitIdenticalFrames) {
  SceneDesc s = paper_hopper(1.5);
  Simulation a(s), b(s);
  std::vector<Frame> fa, fb;
  a.run([&](const Frame& f) { fa.push_back(f); });
  b.run([&](const Frame& f) { fb.push_back(f); });
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t k = 0; k < fa.size(); ++k) {
    EXPECT_EQ(fa[k].position, fb[k].position);
    EXPECT_EQ(fa[k].velocity, fb[k].velocity);
    EXPECT_EQ(fa[k].collisions, fb[k].collisions);
    EXPECT_EQ(fa[k].pairs, fb[k].pairs);
    EXPECT_EQ(fa[k].fields.sxx, fb[k].fields.sxx);
    EXPECT_EQ(fa[k].fields.syy, fb[k].fields.syy);
    EXPECT_EQ(fa[k].diag.collisions, fb[k].diag.collisions);
    EXPECT_EQ(fa[k].diag.kinetic_energy, fb[k].diag.kinetic_energy);
  }
  // A different seed gives a different run.
  s.seed = 2;
  Simulation c(s);
  std::vector<Frame> fc;
  c.run([&](const Frame& f) { fc.push_back(f); });
  EXPECT_NE(fc.back().position, fa.back().position);
}

TEST(Simulation, CloneContinuesIdentically) {
  Simulation a(paper_hopper(2.0));
  a.run_until(0.5, {});
  Simulation b = a.clone();
  Frame la, lb;
  a.run([&](const Frame& f) { la = f; });
  b.run([&](const Frame& f) { lb = f; });
  EXPECT_EQ(la.position, lb.position);
  EXPECT_EQ(la.diag.collisions, lb.diag.collisions);
}

TEST(Simulation, StopFlagEndsAtLastCompleteWindow) {
  SceneDesc s = paper_hopper(100.0);
  Simulation sim(s);
  std::atomic<bool> stop{false};
  std::int64_t frames = 0;
  double last_end = 0;
  const RunStats st = sim.run(
      [&](const Frame& f) {
        ++frames;
        last_end = f.time + f.tau;
        if (frames == 5) stop = true;
      },
      &stop);
  EXPECT_TRUE(st.interrupted);
  EXPECT_FALSE(st.stop_reason.empty());
  EXPECT_EQ(st.frames, frames);
  EXPECT_GE(frames, 5);
  EXPECT_LE(frames, 6);
  EXPECT_GE(st.sim_time, last_end);
  EXPECT_LT(st.sim_time, last_end + s.tau);
}

TEST(Simulation, WallClockWatchdogStops) {
  SceneDesc s = paper_hopper(1000.0);
  s.max_wall_seconds = 0.3;
  Simulation sim(s);
  const RunStats st = sim.run({});
  EXPECT_TRUE(st.interrupted);
  EXPECT_NE(st.stop_reason.find("max_wall_seconds"), std::string::npos) << st.stop_reason;
  EXPECT_LT(st.wall_seconds, 5.0);
}

TEST(Simulation, PaperSystemFitsAndTooManyDisksThrow) {
  SceneDesc s = paper_hopper(1.0);
  EXPECT_NO_THROW(Simulation{s});
  s.n = 1200;
  try {
    Simulation sim(s);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("do not fit in the 20 x 76.5 box"), std::string::npos) << e.what();
  }
  // With a fill height the message names that key and the region it leaves.
  s.n = 300;
  s.fill_height = 10;
  try {
    Simulation sim(s);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("do not fit below init.fill_height = 10 (the 20 x 10 bottom"), std::string::npos)
        << e.what();
  }
}

TEST(Simulation, RandomPlacementHasNoOverlap) {
  SceneDesc s = elastic_gas(400, 0.3);
  s.init = InitKind::Random;
  Simulation sim(s);
  EXPECT_LT(sim.max_overlap(), 0.0);
  SceneDesc dense = elastic_gas(400, 0.85);
  dense.init = InitKind::Random;
  EXPECT_THROW(Simulation{dense}, Error);
}

TEST(Simulation, InitialTemperatureAndZeroDrift) {
  SceneDesc s = elastic_gas(2000, 0.3);
  s.temperature = 0.7;
  Simulation sim(s);
  Frame f0;
  sim.run_until(s.tau, [&](const Frame& f) { f0 = f; });
  double v2 = 0;
  Vec2 p{};
  for (const Vec2& v : f0.velocity) {
    v2 += norm2(v);
    p += v;
  }
  EXPECT_NEAR(v2 / 2 / s.n, 0.7, 1e-12);
  EXPECT_NEAR(p.x, 0.0, 1e-9);
  EXPECT_NEAR(p.y, 0.0, 1e-9);
}

// One disk in a periodic box without gravity: a straight line that wraps.
TEST(Simulation, PeriodicBoxWithoutGravityWrapsAStraightLine) {
  SceneDesc one = elastic_gas(1, 0.01, 5.0);
  Simulation a(one);
  a.set_state({{1.0, 1.0}}, {{3.0, -2.0}});
  Frame last;
  a.run([&](const Frame& f) { last = f; });
  const double t = last.time, L = one.width;
  EXPECT_NEAR(last.position[0].x, std::fmod(1.0 + 3.0 * t, L), 1e-9);
  EXPECT_NEAR(last.position[0].y, std::fmod(1.0 - 2.0 * t + 10 * L, L), 1e-9);
}

// Periodic in x only, with a closed floor and sideways gravity; bidisperse, inelastic.
TEST(Simulation, PeriodicXWithClosedFloorAndSidewaysGravity) {
  SceneDesc s;
  s.n = 200;
  s.width = 15;
  s.height = 30;
  s.periodic_x = true;
  s.base = BaseKind::Closed;
  s.gravity = {0.3, -1.0};
  s.duration = 3.0;
  Simulation b(s);
  const RunStats st = b.run({});
  EXPECT_EQ(st.stop_reason, "");
  EXPECT_LT(b.max_overlap(), 1e-9);
}

// Periodic in y with walls in x (a vertical channel), no outlet.
TEST(Simulation, VerticalChannelPeriodicInY) {
  SceneDesc ch;
  ch.n = 150;
  ch.width = 10;
  ch.height = 30;
  ch.periodic_y = true;
  ch.duration = 3.0;
  Simulation c(ch);
  c.run({});
  EXPECT_LT(c.max_overlap(), 1e-9);
  EXPECT_EQ(c.diagnostics().exits, 0u);
}

// A box of width w and height h whose outlet of width a removes every disk
// that reaches it (p = 0), re-inserting it by `rule`; no pair output.
SceneDesc draining_box(SceneDesc s, double w, double h, double a, ReinsertVelocity rule) {
  s.width = w;
  s.height = h;
  s.opening = a;
  s.reflect_probability = 0.0;
  s.reinsert_velocity = rule;
  s.pairs_every = 0;
  return s;
}

TEST(Simulation, BlockedReinsertionIsRetriedNeverLost) {
  // A narrow box with a wide outlet: disks re-inserted at rest near the lid
  // block the next insertions for a while, so some disks must wait.
  SceneDesc s = small_disks(90, 10.0, 0.05);
  s.temperature = 0.01;
  s = draining_box(s, 8, 12, 5, ReinsertVelocity::Zero);
  Simulation sim(s);
  std::uint64_t most_pending = 0, pending_at_start = 0;
  sim.run([&](const Frame& f) {
    ASSERT_EQ(f.position.size(), 90u);
    ASSERT_LE(f.diag.reinsertions, f.diag.exits);
    // counts are the snapshot at the window start, counters at its end
    double count = 0;
    for (double c : f.fields.count) count += c;
    EXPECT_EQ(count + static_cast<double>(pending_at_start), 90.0);
    pending_at_start = f.diag.exits - f.diag.reinsertions;
    most_pending = std::max(most_pending, pending_at_start);
  });
  const Diagnostics d = sim.diagnostics();
  EXPECT_GT(d.reinsertions, 20u);
  EXPECT_GT(most_pending, 0u);
  EXPECT_EQ(d.reflections, 0u);
  EXPECT_LT(sim.max_overlap(), 1e-9);
}

TEST(Simulation, ReinsertedDisksEnterUnderTheInsertionLine) {
  // Disks start low and re-enter at rest under y = 10 of a 30-high box: none
  // may ever be seen near the top (at the default line they would enter at 29.5).
  SceneDesc s = draining_box(small_disks(30, 20.0, 0.05), 8, 30, 4, ReinsertVelocity::Zero);
  s.fill_height = 6;
  s.insert_height = 10;
  Simulation sim(s);
  double highest = 0;
  sim.run([&](const Frame& f) {
    for (const Vec2& p : f.position) highest = std::max(highest, p.y);
  });
  EXPECT_GT(sim.diagnostics().reinsertions, 20u);
  EXPECT_LT(highest, 10.0);
  EXPECT_GT(highest, 8.0);  // they do come in at the line
  EXPECT_LT(sim.max_overlap(), 1e-9);
}

TEST(Simulation, ColumnReinsertionSamplesTheVelocitiesInTheBox) {
  // Re-entering with the velocity of a disk in the box is neither the exit
  // velocity nor rest: the three rules give three different flows, each
  // deterministic and without overlaps.
  auto run = [](ReinsertVelocity rule) {
    SceneDesc s = small_disks(90, 10.0, 0.05);
    s.temperature = 0.01;
    s = draining_box(s, 10, 20, 5, rule);
    Simulation sim(s);
    double top_vy = 0;  // mean v_y of the disks in the top quarter, over all frames
    int n = 0;
    sim.run([&](const Frame& f) {
      for (std::size_t i = 0; i < f.position.size(); ++i)
        if (f.position[i].y > 15) top_vy += f.velocity[i].y, ++n;
    });
    EXPECT_LT(sim.max_overlap(), 1e-9);
    EXPECT_GT(sim.diagnostics().reinsertions, 20u);
    return top_vy / std::max(n, 1);
  };
  const double keep = run(ReinsertVelocity::Keep), zero = run(ReinsertVelocity::Zero),
               column = run(ReinsertVelocity::Column);
  EXPECT_EQ(column, run(ReinsertVelocity::Column));
  // Exit speeds exceed the typical speed in the box, which exceeds rest.
  EXPECT_LT(keep, column);
  EXPECT_LT(column, zero);
}

// Regression (found in a full paper run at t = 259.35): a touching pair that
// the prediction sees approaching by round-off (dr·dv < 0) while the
// collision re-check sees it receding (dv·n >= 0), or approaching only at
// round-off level (an impulse too small to change any velocity), was
// re-predicted onto the same event at the same time forever. Build such
// pairs and check the run goes on.
void expect_round_off_pair_does_not_freeze_time(bool receding_in_recheck) {
  // Search contact directions and nearly tangential velocities for a case
  // where the floating-point signs come out as wanted and the pair overlaps by round-off.
  // Both disks move (as in a flowing pile): an impulse at round-off level of
  // their speeds then leaves both velocities unchanged.
  const Vec2 p0{10.0, 30.0}, v0{0.3, -0.4};
  Vec2 p1{}, v1{};
  bool found = false;
  for (int k = 1; k < 2'000'000 && !found; ++k) {
    const double th = 0.1 + 1e-6 * k, eps = -1e-18 * (1 + k % 97);
    p1 = p0 + Vec2{std::cos(th), std::sin(th)};
    const Vec2 dr = p1 - p0;  // what the engine computes from the stored positions
    v1 = v0 + (1e-4 * Vec2{-dr.y, dr.x} + eps * dr);
    const Vec2 dv = v1 - v0;
    const double b = dr.x * dv.x + dr.y * dv.y;
    const double c = dr.x * dr.x + dr.y * dr.y - 1.0;
    const double dist = std::sqrt(dr.x * dr.x + dr.y * dr.y);
    const Vec2 n = (1.0 / dist) * dr;
    const double vn = dv.x * n.x + dv.y * n.y;
    found = b < 0.0 && c <= 0.0 && (receding_in_recheck ? vn >= 0.0 : vn < 0.0);
  }
  ASSERT_TRUE(found) << "no round-off pair found: the test would prove nothing";

  SceneDesc s = small_disks(2, 1.0, 0.1);
  s.base = BaseKind::Closed;
  s.gravity = {0.0, 0.0};
  Simulation sim(s);
  sim.set_state({p0, p1}, {v0, v1});
  const RunStats st = sim.run_until(0.5, {});
  EXPECT_FALSE(st.interrupted) << st.stop_reason;
  EXPECT_GE(sim.time(), 0.5);
  EXPECT_LT(st.events, 1000u);  // a few box exits, not a storm
}

TEST(Simulation, PairRecedingInTheRecheckDoesNotFreezeTime) { expect_round_off_pair_does_not_freeze_time(true); }
TEST(Simulation, PairApproachingOnlyByRoundOffDoesNotFreezeTime) { expect_round_off_pair_does_not_freeze_time(false); }

// Regression: with perfectly inelastic disks (e = 0) a pile from the lattice
// froze at t = 9e-8 — three disks moving together, each pair touching and
// "approaching" only by round-off, passed grazing events round at a frozen
// time until the watchdog stopped the run. Such contacts are no collisions.
TEST(Simulation, PerfectlyInelasticPileDoesNotFreezeTime) {
  SceneDesc s;
  s.n = 300;
  s.width = 12;
  s.height = 36;
  s.opening = 4;
  s.reflect_probability = 0;
  s.restitution = 0;
  s.wall_normal = 0;
  s.duration = 0.5;
  s.tau = 0.05;
  Simulation sim(s);
  const RunStats st = sim.run({});
  EXPECT_FALSE(st.interrupted) << st.stop_reason;
  EXPECT_GE(sim.time(), 0.5 - 1e-12);
  EXPECT_GT(st.collisions, 10'000u);  // it moved on: the pile collapsing under gravity
  EXPECT_LT(sim.max_overlap(), 1e-9);
}
