#pragma once
// engine::Simulation — the event-driven hopper. Built from a validated
// SceneDesc; hands out one Frame per window through a callback and never
// holds a pointer back to its caller. Knows nothing of HDF5, GL or analysis.
//
//   engine::Simulation sim(scene);
//   auto stats = sim.run([&](const Frame& f) { writer.append(f); }, &stop_flag,
//                        [](const engine::Progress& p) { print(p); });
//
// CONTRACT (shared with io/, app/): the members below keep these signatures;
// the engine may add more.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/checkpoint.h"
#include "core/frame.h"
#include "core/scene.h"

namespace hopperflow::engine {

struct Progress {
  double sim_time = 0.0, duration = 0.0;
  std::uint64_t events = 0, collisions = 0;
  double wall_seconds = 0.0;
  double events_per_second = 0.0;  // recent rate
};

struct RunStats {
  double sim_time = 0.0;          // simulated time reached
  std::int64_t frames = 0;        // frames emitted
  std::uint64_t events = 0;       // executed events (all kinds)
  std::uint64_t collisions = 0;   // disk–disk collisions
  double wall_seconds = 0.0;
  bool interrupted = false;       // stopped through the stop flag before `duration`
  std::string stop_reason;        // "" if completed; else why (signal, watchdog, wall limit)
};

// Where the engine's work goes (cumulative; `hopper bench` prints it per collision).
struct WorkCounters {
  std::uint64_t collisions = 0;    // disk–disk collisions executed
  std::uint64_t events = 0;        // events executed (all kinds, stale ones excluded)
  std::uint64_t stale = 0;         // popped events whose partner had changed (lazy invalidation)
  std::uint64_t box_exits = 0;     // neighbour-box exits (each rebuilds one neighbour list)
  std::uint64_t predictions = 0;   // neighbourhood scans (full predictions)
};

class SimulationImpl;

class Simulation {
 public:
  // Throws hopperflow::Error if the scene cannot be built (e.g. disks do not fit).
  explicit Simulation(const SceneDesc& scene);
  // Continues a run of `scene` from a checkpoint's state (the same scene, or
  // one differing only in keys that do not touch the trajectory); throws
  // Error if the state does not fit the scene. Emits frames from state.frame on.
  Simulation(const SceneDesc& scene, const EngineState& state);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  using FrameSink = std::function<void(const Frame&)>;
  using ProgressSink = std::function<void(const Progress&)>;
  // Called at every checkpoint (checkpoint_frames(scene) frames apart), after
  // the frame sink has had the frame before it.
  using CheckpointSink = std::function<void(const EngineState&)>;
  void set_checkpoint_sink(CheckpointSink sink);

  // Runs from the current time to scene.duration, emitting a Frame at the end
  // of every window. Checks `stop` (if given) between events and returns early
  // with interrupted = true when it becomes true; the last frame emitted is
  // the last complete window. `progress` is called about once per wall second.
  RunStats run(const FrameSink& on_frame, const std::atomic<bool>* stop = nullptr,
               const ProgressSink& progress = {});

  // Time-independent per-disk data (index = disk id).
  const std::vector<double>& radius() const;
  const std::vector<int>& species() const;  // index into SceneDesc::species
  const SceneDesc& scene() const;

  // --- engine additions (not used by io/app) ---
  // Like run(), but stops at simulated time `t_end` (<= scene.duration);
  // frames are emitted for the windows completed on the way. Used by
  // warm-ups and benchmarks:  sim.run_until(50.0, [](const Frame&) {});
  RunStats run_until(double t_end, const FrameSink& on_frame, const std::atomic<bool>* stop = nullptr,
                     const ProgressSink& progress = {});
  // Replaces positions and velocities at the current time (tests, prepared
  // states); throws Error on a size mismatch. Re-predicts every event.
  void set_state(const std::vector<Vec2>& position, const std::vector<Vec2>& velocity);
  // An independent copy of the whole state (same future trajectory).
  Simulation clone() const;
  double time() const;          // current simulated time
  Diagnostics diagnostics() const;  // cumulative counters and energies now
  // Largest pair overlap sigma - |r_ij| now (<= 0: no overlap), over all disks.
  double max_overlap() const;
  std::size_t bytes_allocated() const;  // heap memory held by the engine state
  WorkCounters work() const;

 private:
  explicit Simulation(std::unique_ptr<SimulationImpl> impl);
  std::unique_ptr<SimulationImpl> impl_;
};

}  // namespace hopperflow::engine
