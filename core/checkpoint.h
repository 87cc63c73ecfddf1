#pragma once
// The state a run is continued from (hopper run --resume): what the engine
// holds at a checkpoint (EngineState) and when checkpoints fall
// (checkpoint_frames). Plain data: the engine fills and reads it, io/ writes
// and reads it (io/checkpoint_file.h), neither sees the other.
//
// A checkpoint is taken at a frame tick: every disk is brought to the common
// time and, right after the state is taken, the engine rebuilds its event
// calendar, neighbour boxes, cell grid and lists from this state alone (in
// an uninterrupted run as well), so a run continued from the state makes the
// very same events as the run that went on. The cadence is therefore part of
// the trajectory, like the seed.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/scene.h"

namespace hopperflow {

// Default cadence: this many disk time units between checkpoints (N = 1000:
// every 10 time units, about 10 s of one core on the paper system).
inline constexpr double kAutoCheckpointWork = 1e4;

// Frames between checkpoints (0: none). An explicit run.checkpoint_every is
// rounded to whole frames (at least one); the default is kAutoCheckpointWork / n,
// and none when that is not shorter than the run.
inline std::int64_t checkpoint_frames(const SceneDesc& s) {
  if (s.checkpoint_every == 0 || !(s.tau > 0)) return 0;
  const auto frames = static_cast<std::int64_t>(std::floor(s.duration / s.tau + 1e-9));
  if (s.checkpoint_every > 0) return std::max<std::int64_t>(1, std::llround(s.checkpoint_every / s.tau));
  const double every = kAutoCheckpointWork / std::max<std::int64_t>(s.n, 1);
  const auto k = std::max<std::int64_t>(1, std::llround(every / s.tau));
  return k < frames ? k : 0;
}

// Everything that decides a run's future at a checkpoint.
struct EngineState {
  double time = 0.0;           // simulated time: the start of window `frame`
  std::int64_t frame = 0;      // index of the next frame to be emitted
  double natural_rate = 0.0;   // the watchdog's yardstick (set from the initial state)
  std::string rng;             // the std::mt19937_64 state in the standard's text form
  // Cumulative counters.
  std::uint64_t events = 0, collisions = 0, wall_collisions = 0, exits = 0, reflections = 0, reinsertions = 0,
                stale = 0, box_exits = 0, predictions = 0;
  // Per disk (index = disk id).
  std::vector<int> species;
  std::vector<Vec2> position, velocity;  // at `time`; a waiting disk: parked position and exit velocity
  std::vector<std::uint32_t> counter;    // event counters (a stored prediction names its partner's)
  std::vector<double> reinsert_at;       // < 0: active; else the time of the waiting disk's next re-insertion try
};

}  // namespace hopperflow
