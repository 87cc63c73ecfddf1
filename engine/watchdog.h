#pragma once
// engine::Watchdog — decides when a run stops before its end: the caller's
// stop flag, the wall-clock limit run.max_wall_seconds, and a run whose cost
// per simulated time has exploded. The event loop asks it every
// kCheckEvery events and at every frame tick, so a run stops within a
// bounded number of events or frames, whichever kind of event it is made of.
//
//   Watchdog dog(scene, disks, natural_rate, stop, progress, {now, events});
//   ... every kCheckEvery events:
//   switch (dog.check({now, events})) {
//     case Watchdog::Verdict::Go: break;
//     case Watchdog::Verdict::Record: /* log the next kStormSample events */ break;
//     case Watchdog::Verdict::Stop: return dog.reason();
//   }
//
// The cost rule: over every kRateEvery events the watchdog measures
// events per disk per unit of simulated time. A run whose rate stays above
// kCostFactor times the scene's natural rate (v / d: the fastest speed its
// energy supplies over the smallest diameter) for kRateStrikes intervals in a
// row, or whose simulated time stands still, is stopped: first the next
// kStormSample events are recorded so that the message can name the disks and
// the kinds of event the storm is made of. The decision counts events and
// simulated time only, never wall time, so the same scene stops at the same
// event on every machine.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

#include "core/scene.h"
#include "engine/simulation.h"

namespace hopperflow::engine {

class Watchdog {
 public:
  static constexpr std::uint64_t kCheckEvery = 4096;     // events between checks of flag and clock
  static constexpr std::uint64_t kRateEvery = 1u << 20;  // events per cost measurement
  static constexpr int kRateStrikes = 4;                 // measurements in a row above the ceiling
  // A dense inelastic pile makes ~1e2-1e3 events per disk per natural time
  // (the demo ~150, e = 0 or u_cut = 1e-5 ~1e3); an inelastic collapse or
  // an energy-injecting u_cut goes beyond 1e5.
  static constexpr double kCostFactor = 1e4;
  static constexpr std::int64_t kStormSample = 4 * 4096;  // events recorded to describe a storm

  struct Reading {
    double now = 0.0;           // simulated time
    std::uint64_t events = 0;   // events executed so far
    std::uint64_t collisions = 0;
  };
  enum class Verdict : std::uint8_t { Go, Record, Stop };

  // natural_rate: v / d of the scene (0: no cost rule, only a frozen time is caught).
  Watchdog(const SceneDesc& scene, std::size_t disks, double natural_rate, const std::atomic<bool>* stop,
           const Simulation::ProgressSink& progress, Reading start);

  // The stop flag, the wall-clock limit and the progress report; the cost
  // rule too if `events` says a measurement is due. Record is returned once
  // per storm; the caller then calls storm_recorded() after kStormSample events.
  Verdict check(Reading r);
  // At a frame tick: the stop flag, the clock and the progress report only.
  Verdict check_tick(Reading r) { return check_flag_and_clock(r); }
  // Ends the storm sampled after Record: the reason names it with `what`.
  void storm_recorded(Reading r, const std::string& what);
  bool recording() const { return recording_; }
  // At a checkpoint: the cost rule starts over from `r`, as in a run
  // continued from that checkpoint (stop flag and clocks go on).
  void restart_cost(Reading r) {
    mark_ = r;
    strikes_ = 0;
    recording_ = false;
    storm_kind_.clear();
  }

  const std::string& reason() const { return reason_; }
  double elapsed() const { return std::chrono::duration<double>(clock::now() - t0_).count(); }

 private:
  using clock = std::chrono::steady_clock;
  Verdict check_flag_and_clock(Reading r);
  void check_cost(Reading r);

  const SceneDesc& scene_;
  double disks_, natural_rate_;
  const std::atomic<bool>* stop_;
  const Simulation::ProgressSink& progress_;
  clock::time_point t0_, last_progress_;
  std::uint64_t events_at_progress_;
  Reading mark_;                 // start of the current cost measurement
  int strikes_ = 0;
  bool recording_ = false;
  std::string storm_kind_;       // what the cost rule found, for the reason
  std::string reason_;
};

}  // namespace hopperflow::engine
