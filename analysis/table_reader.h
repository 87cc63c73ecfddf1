#pragma once
// Reading `hopper analyze` output back: the per-run results of a table
// directory (summary.json plus the curve and map CSVs), so a sweep can be
// re-fitted and its figures redrawn from committed tables once the run
// files are gone.
#include <filesystem>
#include <vector>

#include "analysis/results.h"

namespace hopperflow::analysis {

// True when `path` is a directory holding a summary.json.
bool is_table_dir(const std::filesystem::path& path);

// The runs of one table directory, as analyze_run made them: scalars, fits
// and errors from summary.json; autocorrelation, spatial-correlation curves
// the time-averaged maps and the chain histograms from their CSVs.
// Throws hopperflow::Error naming the file and what is wrong.
//
//   auto runs = read_run_tables("docs/results/paper-range/A6_s1/column");
std::vector<RunAnalysis> read_run_tables(const std::filesystem::path& dir);

}  // namespace hopperflow::analysis
