#include "analysis/batch.h"

#include <fmt/core.h>

#include <chrono>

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
  out.sweep = analyze_sweep(std::move(runs), options.keep_clogged);
  return out;
}

}  // namespace hopperflow::analysis
