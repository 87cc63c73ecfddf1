// The stops of a run: the stop flag and the wall-clock limit are honoured
// whatever the run is made of (frame ticks included), and the watchdog stops
// a run whose cost per simulated time explodes, naming the storm.
// Invariants, not timings: a stop requested from the frame callback ends the
// run within one frame; a wall limit below any measurable time ends it at the
// first check; a storm ends it within a bounded number of events.
#include <gtest/gtest.h>

#include <atomic>
#include <string>

#include "engine/simulation.h"
#include "engine/standard_scenes.h"
#include "engine/watchdog.h"

using namespace hopperflow;
using namespace hopperflow::engine;

namespace {

// One disk at rest in a periodic box without gravity: it never has an event,
// the run is frame ticks only.
SceneDesc disk_at_rest(double duration) {
  SceneDesc s = elastic_gas(1, 0.01, duration);
  s.temperature = 0;
  return s;
}

// Stops a run from its frame callback after `after` frames; returns the frames seen.
std::int64_t stop_after_frames(Simulation& sim, std::int64_t after, RunStats& st) {
  std::atomic<bool> stop{false};
  std::int64_t frames = 0;
  st = sim.run(
      [&](const Frame&) {
        if (++frames == after) stop = true;
      },
      &stop);
  return frames;
}

// Events the watchdog needs at most to stop a storm that began at `onset`
// events: its measurements in a row, the one under way, and the sample.
std::uint64_t storm_bound(std::uint64_t onset) {
  return onset + (Watchdog::kRateStrikes + 2) * Watchdog::kRateEvery + Watchdog::kStormSample +
         Watchdog::kCheckEvery;
}

}  // namespace

// Frame ticks far outnumber events (tau = 1e-7): the stop flag is still seen
// at the next frame.
TEST(Watchdog, StopFlagHonouredWhenTicksOutnumberEvents) {
  SceneDesc s = paper_hopper(0.01);
  s.tau = 1e-7;
  Simulation sim(s);
  RunStats st;
  const std::int64_t frames = stop_after_frames(sim, 5, st);
  EXPECT_TRUE(st.interrupted);
  EXPECT_EQ(st.stop_reason, "stop requested");
  EXPECT_EQ(frames, 5);
  EXPECT_EQ(st.frames, 5);
  EXPECT_LT(st.sim_time, 6 * s.tau);
}

TEST(Watchdog, StopFlagHonouredWithoutAnyEvent) {
  Simulation sim(disk_at_rest(1e5));
  RunStats st;
  const std::int64_t frames = stop_after_frames(sim, 3, st);
  EXPECT_TRUE(st.interrupted);
  EXPECT_EQ(st.events, 0u);
  EXPECT_EQ(frames, 3);
}

// Runs `s` with a wall limit below any measurable time: the run must stop at
// its first check, for the wall limit.
RunStats run_past_wall_limit(SceneDesc s) {
  s.max_wall_seconds = 1e-12;
  Simulation sim(s);
  const RunStats st = sim.run({});
  EXPECT_TRUE(st.interrupted);
  EXPECT_NE(st.stop_reason.find("run.max_wall_seconds"), std::string::npos) << st.stop_reason;
  return st;
}

// With ticks checked, the first check is the first frame, even when nothing
// else happens.
TEST(Watchdog, WallLimitHonouredWithoutAnyEvent) { EXPECT_EQ(run_past_wall_limit(disk_at_rest(1e5)).frames, 1); }

// For a run of events: after at most kCheckEvery events or one frame.
TEST(Watchdog, WallLimitHonouredAtTheFirstCheck) {
  const RunStats st = run_past_wall_limit(demo_hopper(100.0));
  EXPECT_LE(st.frames, 1);
  EXPECT_LE(st.events, Watchdog::kCheckEvery);
}

// u_cut = 1e8 makes every contact elastic and every wall bounce leave at
// 0.1 u_cut: energy pours in and collisions pile up while simulated time
// still advances. The watchdog stops the run and names the storm.
TEST(Watchdog, EnergyInjectingCutOffIsStopped) {
  SceneDesc s = demo_hopper(5.0);
  s.u_cut = 1e8;
  s.max_wall_seconds = 120;  // a safety net: if the watchdog missed, the reason below says so
  Simulation sim(s);
  const RunStats st = sim.run({});
  EXPECT_TRUE(st.interrupted);
  EXPECT_NE(st.stop_reason.find("watchdog: cost per simulated time exploded"), std::string::npos) << st.stop_reason;
  EXPECT_NE(st.stop_reason.find("event storm: disk "), std::string::npos) << st.stop_reason;
  EXPECT_LT(st.sim_time, s.duration);
  EXPECT_LT(st.events, storm_bound(0));
}

// Perfectly inelastic disks and walls without u_cut collapse into clusters
// whose collisions come ever faster: simulated time crawls. Stopped, with
// the disks of the collapse named.
TEST(Watchdog, InelasticCollapseIsStopped) {
  SceneDesc s = demo_hopper(5.0);
  s.u_cut = 0;
  s.restitution = 0;
  s.max_wall_seconds = 120;
  Simulation sim(s);
  const RunStats st = sim.run({});
  EXPECT_TRUE(st.interrupted);
  EXPECT_NE(st.stop_reason.find("watchdog: cost per simulated time exploded"), std::string::npos) << st.stop_reason;
  EXPECT_NE(st.stop_reason.find("event storm: disk "), std::string::npos) << st.stop_reason;
  EXPECT_LT(st.sim_time, 1.0);
}

// The demo's own flow (its steady rate ~1e2 natural rates) is never stopped.
TEST(Watchdog, SteadyFlowIsNotStopped) {
  SceneDesc s = demo_hopper(30.0);
  Simulation sim(s);
  const RunStats st = sim.run({});
  EXPECT_FALSE(st.interrupted) << st.stop_reason;
  EXPECT_GT(st.events, storm_bound(0));  // long enough for the cost rule to have looked
}
