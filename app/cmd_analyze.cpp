// `hopper analyze RUN.h5... -o DIR`: per-run and sweep analysis (paper §III)
// written as tidy CSV tables and summary.json (docs/analysis.md).
#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

#include "analysis/batch.h"
#include "analysis/tables.h"
#include "app/analysis_cli.h"
#include "app/commands.h"
#include "app/existing_outputs.h"
#include "core/error.h"

namespace hopperflow::app {
namespace {

struct AnalyzeArgs {
  std::vector<std::string> files;
  std::string output;
  bool keep_going = false, force = false;
  bool quiet = false, json = false;
  AnalysisCli analysis;
};

void run_analyze(AnalyzeArgs& a) {
  const analysis::AnalysisOptions o = a.analysis.resolved();
  refuse_existing_in(a.output, analysis::table_file_names(), "analysis tables", a.force);
  analysis::BatchResult batch;
  try {
    batch = analysis::analyze_files(a.files, o, a.keep_going, [&](const std::string& line) {
      if (!a.quiet) fmt::print(stderr, "{}\n", line);  // progress
    });
  } catch (const Error& e) {
    if (a.keep_going || a.files.size() < 2) throw;
    throw Error(fmt::format("{}\n(no tables written; --keep-going analyses the other files)", e.what()));
  }
  const auto& sweep = batch.sweep;
  const auto& failed = batch.failed;
  analysis::write_tables(sweep, o, a.output, failed);
  if (a.json) {
    // The summary as written, plus where it went and which files failed.
    const auto summary_path = std::filesystem::path(a.output) / "summary.json";
    std::ifstream in(summary_path);
    nlohmann::json j;
    j["output"] = a.output;
    j["files"] = a.files;
    j["failed"] = nlohmann::json::object();
    for (const auto& [file, why] : failed) j["failed"][file] = why;
    j["summary"] = nlohmann::json::parse(in, nullptr, false);
    fmt::print("{}\n", j.dump(2));
  } else {
    if (!a.quiet) fmt::print("{}", analysis::text_summary(sweep));
    fmt::print("tables and summary.json written to {}\n", a.output);
  }
  if (!failed.empty()) {
    fmt::print(stderr, "hopper analyze: error: {} of {} files failed:\n", failed.size(), a.files.size());
    for (const auto& [file, why] : failed) fmt::print(stderr, "  {}\n", why);
    throw ExitCode{1};
  }
}

}  // namespace

void add_analyze_command(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  auto* cmd = app.add_subcommand("analyze", "Fields, correlations, fitted length/time scales and chains of run files");
  cmd->add_option("runs", args->files,
                  "Run files (H5MD, from `hopper run`) or directories of earlier `hopper analyze` tables "
                  "(their runs are read back as analysed then)")
      ->required();
  cmd->add_option("-o,--output", args->output, "Output directory for the CSV tables and summary.json")->required();
  cmd->add_flag("--force", args->force, "Replace the tables of an earlier analysis in the output directory");
  cmd->add_flag("--keep-going", args->keep_going, "Analyse the other files when one fails (exit status 1 still)");
  cmd->add_flag("-q,--quiet", args->quiet, "Print only where the tables went");
  cmd->add_flag("--json", args->json, "Print summary.json (with the output directory and failed files) on stdout");
  args->analysis.add_to(cmd);
  auto& o = args->analysis.options;
  cmd->add_option("--top-fraction", o.top_fraction, "Fraction of disks kept as frequent colliders")
      ->capture_default_str();
  cmd->add_option("--chain-windows", o.chain_windows, "At most this many windows (after discard) for chains")
      ->capture_default_str();
  cmd->callback([args] { run_analyze(*args); });
}

}  // namespace hopperflow::app
