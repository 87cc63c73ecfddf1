// Checkpoints of engine::Simulation: a run continued from any checkpoint's
// state makes the very frames, bit for bit, of the run that went on.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "core/checkpoint.h"
#include "core/error.h"
#include "engine/simulation.h"
#include "engine/standard_scenes.h"

using namespace hopperflow;
using namespace hopperflow::engine;

namespace {

// Bitwise equality of doubles (a NaN or -0 would show too).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void expect_same_frame(const Frame& a, const Frame& b) {
  SCOPED_TRACE(testing::Message() << "frame " << a.index);
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_EQ(a.pairs, b.pairs);
  for (auto m : {&BoxFields::count, &BoxFields::vx, &BoxFields::vy, &BoxFields::phi, &BoxFields::sxx, &BoxFields::sxy,
                 &BoxFields::syx, &BoxFields::syy, &BoxFields::ncoll})
    EXPECT_TRUE(same_bits(a.fields.*m, b.fields.*m));
  EXPECT_EQ(0, std::memcmp(&a.diag.kinetic_energy, &b.diag.kinetic_energy, sizeof(double)));
  EXPECT_EQ(0, std::memcmp(&a.diag.potential_energy, &b.diag.potential_energy, sizeof(double)));
  EXPECT_EQ(0, std::memcmp(a.diag.stress, b.diag.stress, sizeof a.diag.stress));
  EXPECT_EQ(a.diag.events, b.diag.events);
  EXPECT_EQ(a.diag.collisions, b.diag.collisions);
  EXPECT_EQ(a.diag.wall_collisions, b.diag.wall_collisions);
  EXPECT_EQ(a.diag.exits, b.diag.exits);
  EXPECT_EQ(a.diag.reflections, b.diag.reflections);
  EXPECT_EQ(a.diag.reinsertions, b.diag.reinsertions);
  EXPECT_EQ(a.diag.window_collisions, b.diag.window_collisions);
}

struct Recorded {
  std::vector<Frame> frames;
  std::vector<EngineState> checkpoints;
};

Recorded run_recording(const SceneDesc& s) {
  Recorded r;
  Simulation sim(s);
  sim.set_checkpoint_sink([&](const EngineState& st) { r.checkpoints.push_back(st); });
  sim.run([&](const Frame& f) { r.frames.push_back(f); });
  return r;
}

// Every checkpoint of `s`, continued in a fresh Simulation, gives the same frames.
void expect_every_checkpoint_continues_identically(const SceneDesc& s, std::size_t expected_checkpoints) {
  const Recorded whole = run_recording(s);
  ASSERT_EQ(whole.checkpoints.size(), expected_checkpoints);
  for (const EngineState& st : whole.checkpoints) {
    SCOPED_TRACE(testing::Message() << "continued from frame " << st.frame);
    ASSERT_EQ(st.time, static_cast<double>(st.frame) * s.tau);
    Simulation sim(s, st);
    EXPECT_EQ(sim.time(), st.time);
    std::vector<EngineState> again;
    sim.set_checkpoint_sink([&](const EngineState& later) { again.push_back(later); });
    std::size_t k = static_cast<std::size_t>(st.frame);
    sim.run([&](const Frame& f) {
      ASSERT_LT(k, whole.frames.size());
      expect_same_frame(f, whole.frames[k++]);
    });
    EXPECT_EQ(k, whole.frames.size());
    // The later checkpoints are the same states too.
    ASSERT_FALSE(again.empty() && &st != &whole.checkpoints.back());
    if (!again.empty()) {
      const EngineState& next = *(&st + 1);
      EXPECT_EQ(again.front().position, next.position);
      EXPECT_EQ(again.front().rng, next.rng);
      EXPECT_EQ(again.front().predictions, next.predictions);
    }
  }
}

}  // namespace

TEST(Checkpoint, CadenceDefaultsToWorkPerDiskAndRoundsToFrames) {
  SceneDesc s = paper_hopper(1000);  // 1000 disks, tau 0.05
  EXPECT_EQ(checkpoint_frames(s), 200);  // 10 time units
  s.checkpoint_every = 0;
  EXPECT_EQ(checkpoint_frames(s), 0);
  s.checkpoint_every = 0.12;
  EXPECT_EQ(checkpoint_frames(s), 2);
  s.checkpoint_every = 0.001;
  EXPECT_EQ(checkpoint_frames(s), 1);
  SceneDesc d = demo_hopper(20);  // 300 disks: 33 time units, longer than the run
  EXPECT_EQ(checkpoint_frames(d), 0);
}

TEST(Checkpoint, HopperContinuesBitForBitFromEveryCheckpoint) {
  SceneDesc s = demo_hopper(3.0);  // flowing: exits, reflections, re-insertions
  s.reinsert_velocity = ReinsertVelocity::Column;  // re-insertions draw from the generator too
  s.checkpoint_every = 0.5;
  s.trajectory_every = 1;
  expect_every_checkpoint_continues_identically(s, 5);
}

TEST(Checkpoint, WaitingDisksKeepTheirReinsertionTime) {
  // BlockedReinsertionIsRetriedNeverLost's box: disks wait at the outlet.
  SceneDesc s;
  s.n = 90;
  s.species = {{1.0, 1.0}};
  s.temperature = 0.01;
  s.duration = 6.0;
  s.tau = 0.05;
  s.width = 8;
  s.height = 12;
  s.opening = 5;
  s.reflect_probability = 0.0;
  s.reinsert_velocity = ReinsertVelocity::Zero;
  s.checkpoint_every = 1.0;
  const Recorded whole = run_recording(s);
  std::size_t waiting = 0;
  for (const auto& st : whole.checkpoints)
    for (double t : st.reinsert_at) waiting += t >= 0;
  ASSERT_GT(waiting, 0u) << "no checkpoint caught a disk waiting for re-insertion";
  expect_every_checkpoint_continues_identically(s, 5);
}

TEST(Checkpoint, PeriodicGasWithTheHorizonQueueContinuesIdentically) {
  SceneDesc s = elastic_gas(600, 0.6, 4.0);  // >= 512 disks: heap plus time buckets
  s.checkpoint_every = 1.0;
  expect_every_checkpoint_continues_identically(s, 3);
}

TEST(Checkpoint, CheckpointsAreTakenWithoutASinkToo) {
  // The cadence is part of the trajectory: with or without a sink the frames are the same.
  SceneDesc s = demo_hopper(1.5);
  s.checkpoint_every = 0.5;
  const Recorded with = run_recording(s);
  Simulation sim(s);
  std::size_t k = 0;
  sim.run([&](const Frame& f) { expect_same_frame(f, with.frames[k++]); });
  EXPECT_EQ(k, with.frames.size());
}

TEST(Checkpoint, StateThatDoesNotFitTheSceneIsRefused) {
  SceneDesc s = demo_hopper(1.5);
  s.checkpoint_every = 0.5;
  const Recorded r = run_recording(s);
  ASSERT_FALSE(r.checkpoints.empty());
  EngineState st = r.checkpoints.front();
  {
    EngineState bad = st;
    bad.position.pop_back();
    EXPECT_THROW(Simulation(s, bad), Error);
  }
  {
    EngineState bad = st;
    bad.time += 0.01;
    EXPECT_THROW(Simulation(s, bad), Error);
  }
  {
    EngineState bad = st;
    bad.rng = "not a generator";
    EXPECT_THROW(Simulation(s, bad), Error);
  }
  SceneDesc other = s;
  other.seed = 7;  // another lattice order of species
  EXPECT_THROW(Simulation(other, st), Error);
}
