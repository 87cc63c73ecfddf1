// `hopper bench [--json] [--quick] [--repeats K]`: collisions per second of
// the engine on fixed scenes (median of K repeats, one core). With --render
// RUN.h5 it measures movie rendering instead (app/bench_render.h). Each scene is
// warmed up once (into dense flow / equilibrium); every repeat continues an
// identical copy of that state for a fixed number of collisions, so repeats
// differ only by machine noise.
#include <fmt/core.h>
#include <fmt/ranges.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/bench_render.h"
#include "app/commands.h"
#include "core/error.h"
#include "engine/simulation.h"
#include "engine/standard_scenes.h"

namespace hopperflow::app {
namespace {

struct BenchScene {
  std::string name;
  std::string description;
  SceneDesc scene;
  double warmup_time = 0;             // simulated time before measuring (if > 0)
  double warmup_collisions_per_disk = 0;  // else: equilibrate this many collisions per disk
  std::uint64_t collisions = 0;       // measured per repeat
};

struct BenchResult {
  BenchScene bench;
  double warmup_seconds = 0, warmup_sim_time = 0;
  std::vector<double> rates;       // collisions per CPU second of this thread, per repeat
  std::vector<double> wall_rates;  // collisions per wall-clock second, per repeat
  std::vector<double> events_per_collision;
  double stale_per_collision = 0, box_exits_per_collision = 0, predictions_per_collision = 0;  // last repeat
  double median = 0, wall_median = 0;
  double engine_bytes_per_disk = 0, rss_bytes_per_disk = 0;
};

// Resident set size of this process in bytes (Linux), 0 if unknown.
double resident_bytes() {
  std::ifstream f("/proc/self/status");
  std::string key;
  while (f >> key) {
    if (key == "VmRSS:") {
      double kib = 0;
      f >> kib;
      return kib * 1024.0;
    }
    f.ignore(4096, '\n');
  }
  return 0;
}

// CPU time of the calling thread: unlike wall time it is not inflated when
// other processes share the core, so it measures the engine, not the load.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

std::vector<BenchScene> scenes(bool quick) {
  std::vector<BenchScene> out;
  BenchScene hopper;
  hopper.name = "paper_hopper";
  hopper.description = "paper hopper, N = 1000, opening 6, frames every 0.05 with fields and pairs";
  hopper.scene = engine::paper_hopper(1e9);
  hopper.warmup_time = quick ? 2.0 : 5.0;
  hopper.collisions = quick ? 300'000 : 3'000'000;
  out.push_back(hopper);
  // Elastic gas: equilibrated for a number of collisions per disk, then measured.
  for (const auto& [n, warm] : {std::pair<std::int64_t, double>{1000, 100}, {100'000, 30}}) {
    BenchScene gas;
    gas.name = fmt::format("gas_{}", n);
    gas.description = fmt::format("elastic monodisperse gas, phi = 0.70, periodic, no gravity, N = {}", n);
    gas.scene = engine::elastic_gas(n, 0.70, 1e9);
    gas.warmup_collisions_per_disk = quick ? warm / 5 : warm;
    gas.collisions = quick ? 300'000 : 4'000'000;
    out.push_back(gas);
  }
  return out;
}

// Runs `sim` in chunks of simulated time until `collisions` more collisions happened.
engine::RunStats run_collisions(engine::Simulation& sim, std::uint64_t collisions, double chunk) {
  engine::RunStats total;
  const std::uint64_t target = sim.diagnostics().collisions + collisions;
  double t = sim.time();
  while (sim.diagnostics().collisions < target) {
    const engine::RunStats st = sim.run_until(t += chunk, {});
    total.events += st.events;
    total.collisions += st.collisions;
    total.wall_seconds += st.wall_seconds;
  }
  return total;
}

BenchResult run_bench(const BenchScene& b, int repeats, bool verbose) {
  using clock = std::chrono::steady_clock;
  BenchResult r;
  r.bench = b;
  const double rss0 = resident_bytes();
  const auto t0 = clock::now();
  engine::Simulation warm(b.scene);
  const double n = static_cast<double>(b.scene.n);
  r.rss_bytes_per_disk = (resident_bytes() - rss0) / n;
  // Warm-up; also yields the collision rate per unit simulated time for chunking.
  if (b.warmup_time > 0) {
    warm.run_until(b.warmup_time, {});
  } else {
    double t = 0, dt = 0.01;
    const auto target = static_cast<std::uint64_t>(b.warmup_collisions_per_disk * n);
    while (warm.diagnostics().collisions < target) {
      warm.run_until(t += dt, {});
      dt *= 1.5;
    }
  }
  // After the warm-up: the event queue's time buckets (large systems) fill only once events run.
  r.engine_bytes_per_disk = static_cast<double>(warm.bytes_allocated()) / n;
  r.warmup_seconds = std::chrono::duration<double>(clock::now() - t0).count();
  r.warmup_sim_time = warm.time();
  const double per_time = static_cast<double>(warm.diagnostics().collisions) / std::max(1e-9, warm.time());
  const double chunk = std::max(1e-3, static_cast<double>(b.collisions) / per_time / 20.0);
  for (int k = 0; k < repeats; ++k) {
    engine::Simulation sim = warm.clone();
    const engine::WorkCounters w0 = sim.work();
    const double cpu0 = thread_cpu_seconds();
    const engine::RunStats st = run_collisions(sim, b.collisions, chunk);
    const double cpu = thread_cpu_seconds() - cpu0;
    const engine::WorkCounters w1 = sim.work();
    const double nc = static_cast<double>(w1.collisions - w0.collisions);
    r.stale_per_collision = static_cast<double>(w1.stale - w0.stale) / nc;
    r.box_exits_per_collision = static_cast<double>(w1.box_exits - w0.box_exits) / nc;
    r.predictions_per_collision = static_cast<double>(w1.predictions - w0.predictions) / nc;
    r.rates.push_back(static_cast<double>(st.collisions) / cpu);
    r.wall_rates.push_back(static_cast<double>(st.collisions) / st.wall_seconds);
    r.events_per_collision.push_back(static_cast<double>(st.events) / static_cast<double>(st.collisions));
    if (verbose)
      fmt::print(stderr, "  {} repeat {}: {:.3g} collisions/s CPU, {:.3g} wall\n", b.name, k + 1, r.rates.back(),
                 r.wall_rates.back());
  }
  r.median = median(r.rates);
  r.wall_median = median(r.wall_rates);
  return r;
}

// The kernel's transparent-huge-page mode ("always", "madvise", "never"; "" if
// unknown): the engine asks for huge pages for its large arrays, which the
// large-system numbers depend on, and "never" refuses them.
std::string huge_page_mode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  std::getline(in, line);
  const auto open = line.find('['), close = line.find(']');
  return open != std::string::npos && close > open ? line.substr(open + 1, close - open - 1) : "";
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("bench", "Engine speed: collisions per second on fixed scenes (median of repeats)");
  struct Options {
    bool json = false, quick = false;
    int repeats = 0;
    double neighbour_box = 0;  // 0: each scene's own
    std::vector<std::string> only;
    std::string render, against;
    std::vector<std::string> sizes;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_flag("--json", opt->json, "Print the results as JSON on stdout");
  cmd->add_flag("--quick", opt->quick, "Short smoke version (short warm-up, few collisions, 2 repeats)");
  cmd->add_option("--repeats", opt->repeats, "Repeats per scene (default 5, --quick 2)")->check(CLI::Range(1, 100));
  cmd->add_option("--scene", opt->only, "Only these scenes (paper_hopper, gas_1000, gas_100000)");
  cmd->add_option("--neighbour-box", opt->neighbour_box,
                  "Neighbour-box half-width h for every scene, in smallest diameters (the scene key "
                  "run.neighbour_box; default 0.25): shorter lists against more rebuilds")
      ->check(CLI::Range(0.01, kMaxNeighbourBox));
  cmd->add_option("--render", opt->render,
                  "Measure `hopper render` on this run file instead: frames per CPU second (all threads) and per "
                  "wall second at 1920x1080 and 3840x2160 (default 3 repeats)");
  cmd->add_option("--against", opt->against,
                  "With --render: another hopper binary (e.g. main's build) measured alternately with this one");
  cmd->add_option("--size", opt->sizes, "With --render: frame sizes WxH (default 1920x1080 3840x2160)");
  cmd->callback([opt] {
    if (opt->render.empty() && (!opt->against.empty() || !opt->sizes.empty()))
      throw Error("hopper bench: --against and --size need --render RUN.h5");
    if (!opt->render.empty()) {
      RenderBenchOptions r;
      r.run = opt->render;
      r.against = opt->against;
      if (!opt->sizes.empty()) r.sizes = opt->sizes;
      if (opt->repeats > 0) r.repeats = opt->repeats;
      r.json = opt->json;
      run_render_bench(r);
      return;
    }
    const int repeats = opt->repeats > 0 ? opt->repeats : (opt->quick ? 2 : 5);
    std::vector<BenchResult> results;
    for (BenchScene b : scenes(opt->quick)) {
      if (!opt->only.empty() && std::find(opt->only.begin(), opt->only.end(), b.name) == opt->only.end()) continue;
      if (opt->neighbour_box > 0) b.scene.neighbour_box = opt->neighbour_box;
      if (!opt->json) fmt::print(stderr, "bench {}: {} ...\n", b.name, b.description);
      results.push_back(run_bench(b, repeats, !opt->json));
    }
    if (results.empty()) throw Error("hopper bench: no scene selected (known: paper_hopper, gas_1000, gas_100000)");
    if (opt->json) {
      nlohmann::json j;
      j["compiler"] = fmt::format("g++ {}.{}", __GNUC__, __GNUC_MINOR__);
      j["flags"] = "-O3 -fno-math-errno -ffp-contract=off (deterministic: no -ffast-math)";
      j["quick"] = opt->quick;
      j["transparent_huge_pages"] = huge_page_mode();
      for (const BenchResult& r : results) {
        nlohmann::json s;
        s["name"] = r.bench.name;
        s["description"] = r.bench.description;
        s["particles"] = r.bench.scene.n;
        s["neighbour_box"] = r.bench.scene.neighbour_box;
        s["collisions_per_second"] = r.median;
        s["repeats"] = r.rates;
        s["collisions_per_wall_second"] = r.wall_median;
        s["repeats_wall"] = r.wall_rates;
        s["collisions_per_repeat"] = r.bench.collisions;
        s["events_per_collision"] = median(r.events_per_collision);
        s["stale_per_collision"] = r.stale_per_collision;
        s["box_exits_per_collision"] = r.box_exits_per_collision;
        s["predictions_per_collision"] = r.predictions_per_collision;
        s["warmup_sim_time"] = r.warmup_sim_time;
        s["warmup_seconds"] = r.warmup_seconds;
        s["engine_bytes_per_disk"] = r.engine_bytes_per_disk;
        s["rss_bytes_per_disk"] = r.rss_bytes_per_disk;
        j["scenes"].push_back(s);
      }
      fmt::print("{}\n", j.dump(2));
      return;
    }
    fmt::print("{:<14} {:>8} {:>14} {:>20} {:>12} {:>12} {:>12} {:>10}\n", "scene", "N", "collisions/s", "min..max",
               "(wall)", "events/coll", "bytes/disk", "warm-up");
    for (const BenchResult& r : results) {
      const auto [lo, hi] = std::minmax_element(r.rates.begin(), r.rates.end());
      fmt::print("{:<14} {:>8} {:>14.4g} {:>20} {:>12.4g} {:>12.3f} {:>12.0f} {:>9.3g}s\n", r.bench.name, r.bench.scene.n,
                 r.median, fmt::format("{:.3g}..{:.3g}", *lo, *hi), r.wall_median, median(r.events_per_collision),
                 r.engine_bytes_per_disk, r.warmup_seconds);
    }
    fmt::print("work per collision (last repeat):");
    for (const BenchResult& r : results)
      fmt::print("  {}: {:.2f} scans, {:.2f} stale, {:.2f} box exits (h = {:g});", r.bench.name,
                 r.predictions_per_collision, r.stale_per_collision, r.box_exits_per_collision,
                 r.bench.scene.neighbour_box);
    fmt::print("\n");
    const std::string thp = huge_page_mode();
    fmt::print("transparent huge pages: {}{}\n", thp.empty() ? "unknown" : thp,
               thp == "never" ? " (the engine's large arrays get 4 KiB pages: large systems run slower)" : "");
    fmt::print("collisions/s: median over {} repeats of {} collisions each, per CPU second of the engine thread "
               "(wall-clock rate in '(wall)'; --quick: {}); bytes/disk = engine allocations (RSS growth: {})\n",
               repeats, opt->quick ? "3e5" : "3e6-4e6", opt->quick ? "yes" : "no",
               fmt::join([&] {
                 std::vector<std::string> v;
                 for (const auto& r : results) v.push_back(fmt::format("{} {:.0f}", r.bench.name, r.rss_bytes_per_disk));
                 return v;
               }(), ", "));
  });
}

}  // namespace hopperflow::app
