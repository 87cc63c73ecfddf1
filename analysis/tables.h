#pragma once
// Output of `hopper analyze`: tidy CSV tables and summary.json (docs/analysis.md
// documents every column and key), and a short summary.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/results.h"

namespace hopperflow::analysis {

// Writes every table and summary.json into `dir` (created if missing).
// `failed` lists files that could not be analysed (--keep-going) with the
// reason; they go into summary.json. Throws hopperflow::Error naming the file
// that cannot be written.
//
//   write_tables(sweep, options, "out/tables", {});
void write_tables(const SweepAnalysis& sweep, const AnalysisOptions& options, const std::filesystem::path& dir,
                  const std::vector<std::pair<std::string, std::string>>& failed);

// The summary.json document.
nlohmann::json summary_json(const SweepAnalysis& sweep, const AnalysisOptions& options,
                            const std::vector<std::pair<std::string, std::string>>& failed);

// The names of the files write_tables writes into its directory.
const std::vector<std::string>& table_file_names();

// A few human-readable lines: per run v_flow, flux, τ_0.1, λ; then the sweep fits.
std::string text_summary(const SweepAnalysis& sweep);

}  // namespace hopperflow::analysis
