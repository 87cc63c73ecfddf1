// Performance on a paper-size run (ctest -L validate): 20 000 frames of
// 10 x 39 boxes, N = 1000, positions every 4th frame, pairs every frame.
// The synthetic file is written once (HOPPER_PAPER_SIZE_RUN or /dev/shm).
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "analysis/correlation.h"
#include "analysis/results.h"
#include "core/error.h"
#include "io/run_reader.h"
#include "tests/support/synthetic_fields.h"
#include "tests/support/synthetic_run_file.h"

namespace hopperflow::analysis {
namespace {

namespace fs = std::filesystem;

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Times are printed, not asserted (speed targets belong to benchmarks, not to
// tests that fail on a slow machine); memory does not depend on the machine.
TEST(ValidatePaperSize, AnalysisOfAPaperSizeRunStaysUnderTwoGiB) {
  const char* env = std::getenv("HOPPER_PAPER_SIZE_RUN");
  const fs::path path = env ? fs::path(env) : fs::path("/dev/shm/hopper_paper_size_synthetic.h5");
  if (fs::exists(path)) {  // a file from an older run-file format is rewritten
    try {
      io::RunReader probe(path);
    } catch (const Error&) {
      fs::remove(path);
    }
  }
  if (!fs::exists(path)) {
    testdata::SyntheticRun s;
    s.frames = 20000;
    s.n = 1000;
    s.width = 20;
    s.height = 76.5;
    s.discard = 500;
    s.region_y0 = 35;
    s.region_y1 = 70;
    s.trajectory_every = 4;
    s.pairs_every = 1;
    s.background_pairs = 2000;
    const auto t = std::chrono::steady_clock::now();
    testdata::write_synthetic_run(path, s);
    fmt::print("wrote {} ({:.0f} MiB) in {:.1f} s\n", path.string(), fs::file_size(path) / 1048576.0, seconds_since(t));
  }
  io::RunReader run(path);
  const double cpu0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  const RunAnalysis r = analyze_run(run, {});
  const double wall = seconds_since(t0), cpu = cpu_seconds() - cpu0;
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const double peak_mib = u.ru_maxrss / 1024.0;
  fmt::print("analyze_run: {} frames, {} chain windows: wall {:.2f} s, cpu {:.2f} s, peak RSS {:.0f} MiB\n", r.frames,
             r.chains.windows, wall, cpu, peak_mib);
  EXPECT_EQ(r.frames, 10000);
  EXPECT_LT(peak_mib, 2048.0);
}

TEST(ValidatePaperSize, FftVersusDirectLaggedSums) {
  // One quantity of a paper run: 10 000 frames x 144 region boxes, 200 lags, 10 blocks.
  const auto x = fluctuations(testdata::ar1_series(10000, 144, 0.9, 1));
  const auto blocks = time_blocks(x.rows(), 10);
  auto time = [&](LagMethod m) {
    const auto t = std::chrono::steady_clock::now();
    const auto s = lagged_sums(x, blocks, 200, m);
    return std::make_pair(seconds_since(t), s[0].S(5, 0));
  };
  const auto [fft, a] = time(LagMethod::fft);
  const auto [direct, b] = time(LagMethod::direct);
  fmt::print("lagged sums, 144 boxes x 10000 frames, 200 lags: fft {:.3f} s, direct {:.3f} s (x{:.1f})\n", fft, direct,
             direct / fft);
  EXPECT_NEAR(a, b, 1e-9 * std::abs(b));  // same sums; the speed ratio is printed above
}

}  // namespace
}  // namespace hopperflow::analysis
