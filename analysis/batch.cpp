#include "analysis/batch.h"

#include <fmt/core.h>

#include <chrono>

#include "analysis/table_reader.h"
#include "core/error.h"
#include "io/run_reader.h"

namespace hopperflow::analysis {

void validate_options(const AnalysisOptions& o) {
  if (!(o.top_fraction > 0 && o.top_fraction <= 1))
    throw Error(fmt::format("--top-fraction must be in (0, 1], got {:g}", o.top_fraction));
  if (!(o.beta > 0)) throw Error(fmt::format("--beta must be > 0, got {:g}", o.beta));
  if (!(o.max_lag > 0)) throw Error(fmt::format("--max-lag must be > 0, got {:g}", o.max_lag));
  if (o.blocks < 2) throw Error(fmt::format("--blocks must be at least 2, got {}", o.blocks));
  if (o.bootstrap < 0) throw Error(fmt::format("--bootstrap must be >= 0, got {}", o.bootstrap));
  if (!(o.clog_time > 0)) throw Error(fmt::format("--clog-time must be > 0, got {:g}", o.clog_time));
  if (o.region_from_top0.has_value() != o.region_from_top1.has_value() ||
      (o.region_from_top0 && !(*o.region_from_top1 > *o.region_from_top0 && *o.region_from_top0 >= 0)))
    throw Error("--region-from-top needs two depths d0,d1 below the insertion line with 0 <= d0 < d1");
  if (o.region_from_top0 && (o.region_y0 || o.region_y1))
    throw Error("--region-from-top and --region-y both set the analysis region: give one of them");
  if (!(o.window_v_min >= 0)) throw Error(fmt::format("--fit-window: v_min must be >= 0, got {:g}", o.window_v_min));
  if (o.window_count < 2) throw Error(fmt::format("--fit-window: need at least 2 rates, got {}", o.window_count));
  if (!(o.fixed_a0 >= 0)) throw Error(fmt::format("--fixed-a0 must be >= 0, got {:g}", o.fixed_a0));
  if (o.discard && !(*o.discard >= 0)) throw Error(fmt::format("--discard must be >= 0, got {:g}", *o.discard));
}

BatchResult analyze_files(const std::vector<std::string>& files, const AnalysisOptions& options, bool keep_going,
                          const std::function<void(const std::string&)>& log) {
  validate_options(options);
  std::vector<RunAnalysis> runs;
  BatchResult out;
  for (const auto& file : files) {
    const auto start = std::chrono::steady_clock::now();
    try {
      if (is_table_dir(file)) {
        // Earlier `hopper analyze` output: its runs as they were analysed then.
        auto from_tables = read_run_tables(file);
        const auto n = from_tables.size();
        for (auto& r : from_tables) runs.push_back(std::move(r));
        if (log) log(fmt::format("read {} analysed run{} from the tables in {}", n, n == 1 ? "" : "s", file));
        continue;
      }
      io::RunReader run(file);
      runs.push_back(analyze_run(run, options));
    } catch (const Error& e) {
      std::string why = e.what();
      if (why.find(file) == std::string::npos) why = file + ": " + why;
      if (!keep_going) throw Error(why);
      out.failed.emplace_back(file, why);
      continue;
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (log) log(fmt::format("analysed {} ({} frames) in {:.2f} s", file, runs.back().frames, secs));
  }
  if (runs.empty()) {
    std::string why;
    for (const auto& [file, message] : out.failed) why += "\n  " + message;
    throw Error(fmt::format("none of the {} run files could be analysed:{}", files.size(), why));
  }
  out.sweep = analyze_sweep(std::move(runs), options);
  return out;
}

}  // namespace hopperflow::analysis
