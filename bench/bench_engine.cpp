// Google Benchmark micro-benchmarks of the engine's building blocks and a
// short whole-engine run (not part of ctest; `hopper bench` is the reference).
//   build-engine/bench/bench_engine --benchmark_filter=Queue
#include <benchmark/benchmark.h>

#include <vector>

#include "engine/event_queue.h"
#include "engine/predictors.h"
#include "engine/rng.h"
#include "engine/simulation.h"
#include "engine/standard_scenes.h"

using namespace hopperflow;
using namespace hopperflow::engine;

namespace {

struct PairCase {
  Vec2 dr, dv;
};

std::vector<PairCase> random_pairs(std::size_t n) {
  Rng rng(1);
  std::vector<PairCase> v(n);
  for (auto& c : v) {
    c.dr = {rng.uniform(-2, 2), rng.uniform(-2, 2)};
    c.dv = {rng.uniform(-1, 1), rng.uniform(-1, 1)};
  }
  return v;
}

void BM_DiskDiskTime(benchmark::State& state) {
  const auto cases = random_pairs(4096);
  std::size_t k = 0;
  for (auto _ : state) {
    const PairCase& c = cases[k++ & 4095];
    benchmark::DoNotOptimize(disk_disk_time(c.dr, c.dv, 1.0));
  }
}
BENCHMARK(BM_DiskDiskTime);

void BM_FirstDownwardCrossing(benchmark::State& state) {
  Rng rng(2);
  std::vector<double> h(4096), v(4096);
  for (std::size_t i = 0; i < h.size(); ++i) {
    h[i] = rng.uniform(0, 1);
    v[i] = rng.uniform(-1, 1);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ & 4095;
    benchmark::DoNotOptimize(first_downward_crossing(h[i], v[i], -1.0));
  }
}
BENCHMARK(BM_FirstDownwardCrossing);

void BM_CornerQuartic(benchmark::State& state) {
  const auto cases = random_pairs(4096);
  std::size_t k = 0;
  for (auto _ : state) {
    const PairCase& c = cases[k++ & 4095];
    benchmark::DoNotOptimize(corner_time(c.dr, c.dv, {0, -1}, 0.5, 1.0));
  }
}
BENCHMARK(BM_CornerQuartic);

// The engine's access pattern: the top key gets a later time (its next event).
void BM_QueueReplaceTop(benchmark::State& state) {
  const auto n = static_cast<std::uint32_t>(state.range(0));
  EventQueue q(n);
  Rng rng(3);
  for (std::uint32_t k = 0; k < n; ++k) q.update(k, rng.uniform());
  for (auto _ : state) q.update(q.top_key(), q.top_time() + rng.uniform());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_QueueReplaceTop)->Arg(1000)->Arg(100000)->Arg(1000000);

void BM_EngineGas(benchmark::State& state) {
  Simulation warm(elastic_gas(state.range(0), 0.70, 1e9));
  warm.run_until(2.0, {});
  std::uint64_t collisions = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Simulation sim = warm.clone();
    state.ResumeTiming();
    collisions += sim.run_until(sim.time() + 1.0, {}).collisions;
  }
  state.counters["collisions/s"] = benchmark::Counter(static_cast<double>(collisions), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EngineGas)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
