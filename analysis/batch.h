#pragma once
// Analyse a list of run files: the loop shared by `hopper analyze` and any
// other command that needs a SweepAnalysis from files (e.g. figures).
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/results.h"

namespace hopperflow::analysis {

// Throws hopperflow::Error naming the option when a setting is out of range.
void validate_options(const AnalysisOptions& options);

struct BatchResult {
  SweepAnalysis sweep;
  std::vector<std::pair<std::string, std::string>> failed;  // (file, message) with keep_going
};

// Opens and analyses every file, then analyze_sweep. A directory holding a
// summary.json is earlier `hopper analyze` output: its runs are read back as
// analysed then (the per-run options of that analysis hold; `options` only
// sets the sweep fits). A file that fails throws
// its message (always naming the file) unless `keep_going`, in which case it
// is recorded in `failed`; throws if no file is left. `log` (optional) gets
// one line per analysed file with its time.
//
//   auto b = analyze_files({"runs/a.h5", "runs/b.h5"}, {}, false, [](const std::string& l) { puts(l.c_str()); });
BatchResult analyze_files(const std::vector<std::string>& files, const AnalysisOptions& options, bool keep_going,
                          const std::function<void(const std::string&)>& log = {});

}  // namespace hopperflow::analysis
