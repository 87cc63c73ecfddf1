#pragma once
// `hopper bench --render RUN.h5 [--against OTHER_HOPPER]`: movie speed, frames
// rendered + encoded per CPU second of the whole `hopper render` process (all
// threads: drawing, llvmpipe, colour conversion, x264) and per wall second, at
// 1920x1080 and 3840x2160. Each measurement is one `hopper render` child
// process (the default dashboard, no panel table); with --against, the other
// binary renders the same range before each of ours, alternately, so both
// see the same load.
#include <filesystem>
#include <string>
#include <vector>

namespace hopperflow::app {

struct RenderBenchOptions {
  std::filesystem::path run;
  std::filesystem::path against;        // empty: this binary only
  std::vector<std::string> sizes = {"1920x1080", "3840x2160"};
  double t0 = -1;                       // < 0: 40 % into the stored positions
  double duration_1080 = 20;            // time units rendered at <= 1920x1080 (201 frames)
  double duration_large = 5;            // above 1920x1080 (51 frames)
  int repeats = 3;
  bool json = false;
};

void run_render_bench(const RenderBenchOptions& opt);

}  // namespace hopperflow::app
