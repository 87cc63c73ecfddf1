#include "engine/watchdog.h"

#include <fmt/core.h>

#include <cmath>

namespace hopperflow::engine {

Watchdog::Watchdog(const SceneDesc& scene, std::size_t disks, double natural_rate, const std::atomic<bool>* stop,
                   const Simulation::ProgressSink& progress, Reading start)
    : scene_(scene),
      disks_(static_cast<double>(disks > 0 ? disks : 1)),
      natural_rate_(natural_rate),
      stop_(stop),
      progress_(progress),
      t0_(clock::now()),
      last_progress_(t0_),
      events_at_progress_(start.events),
      mark_(start) {}

Watchdog::Verdict Watchdog::check_flag_and_clock(Reading r) {
  if (stop_ && stop_->load(std::memory_order_relaxed)) {
    reason_ = "stop requested";
    return Verdict::Stop;
  }
  const auto wall = clock::now();
  const double secs = std::chrono::duration<double>(wall - t0_).count();
  if (scene_.max_wall_seconds > 0 && secs > scene_.max_wall_seconds) {
    reason_ = fmt::format("watchdog: wall-time limit run.max_wall_seconds = {:g} s exceeded at t = {:.6g}",
                          scene_.max_wall_seconds, r.now);
    return Verdict::Stop;
  }
  const double since = std::chrono::duration<double>(wall - last_progress_).count();
  if (progress_ && since >= 1.0) {
    Progress p;
    p.sim_time = r.now;
    p.duration = scene_.duration;
    p.events = r.events;
    p.collisions = r.collisions;
    p.wall_seconds = secs;
    p.events_per_second = (r.events - events_at_progress_) / since;
    progress_(p);
    last_progress_ = wall;
    events_at_progress_ = r.events;
  }
  return Verdict::Go;
}

Watchdog::Verdict Watchdog::check(Reading r) {
  if (check_flag_and_clock(r) == Verdict::Stop) return Verdict::Stop;
  if (recording_ || r.events - mark_.events < kRateEvery) return Verdict::Go;
  check_cost(r);
  mark_ = r;
  if (strikes_ < kRateStrikes) return Verdict::Go;
  recording_ = true;
  return Verdict::Record;
}

void Watchdog::check_cost(Reading r) {
  const double dt = r.now - mark_.now;
  const double events = static_cast<double>(r.events - mark_.events);
  // Frozen: less simulated time than the round-off of the clock itself.
  if (!(dt > 1e-12 * std::max(1.0, std::abs(r.now)))) {
    if (++strikes_ == kRateStrikes) storm_kind_ = fmt::format("simulated time stuck near t = {:.9g}", r.now);
    return;
  }
  const double rate = events / (disks_ * dt);
  if (!(natural_rate_ > 0 && rate > kCostFactor * natural_rate_)) {
    strikes_ = 0;
    return;
  }
  if (++strikes_ == kRateStrikes)
    storm_kind_ = fmt::format(
        "cost per simulated time exploded: {:.3g} events per disk per time unit from t = {:.6g} to {:.6g}, "
        "more than {:g} times the scene's natural rate {:.3g} (v/d: the fastest speed its energy supplies over "
        "the smallest diameter)",
        rate, mark_.now, r.now, kCostFactor, natural_rate_);
}

void Watchdog::storm_recorded(Reading r, const std::string& what) {
  reason_ = fmt::format("watchdog: {} (after {} events; event storm: {})", storm_kind_, r.events, what);
}

}  // namespace hopperflow::engine
