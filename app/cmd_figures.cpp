// `hopper figures RUN.h5... -o DIR [--format png|svg|pdf]`: panels of the paper's 13 figures,
// each with a CSV of the plotted numbers (docs/movies-and-figures.md, Figures).
#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <memory>

#include "analysis/batch.h"
#include "analysis/results.h"
#include "app/analysis_cli.h"
#include "app/commands.h"
#include "app/existing_outputs.h"
#include "core/error.h"
#include "render/figures/figures.h"

namespace hopperflow::app {
namespace {

struct FiguresArgs {
  std::vector<std::string> files;
  std::string output;
  int width = 1200;
  double scale = 1.0;
  std::string format = "png";
  bool quiet = false, json = false, force = false;
  AnalysisCli analysis;
};

void run_figures(FiguresArgs& a) {
  if (a.width < 600 || a.width > 8000) throw Error(fmt::format("--width must be in [600, 8000] px, got {}", a.width));
  if (!(a.scale >= 0.5 && a.scale <= 4)) throw Error(fmt::format("--scale must be in [0.5, 4], got {:g}", a.scale));
  const auto format = render::plot::parse_file_format(a.format);
  analysis::AnalysisOptions o = a.analysis.resolved();
  o.chain_windows = 0;  // no figure shows chains
  if (!(o.beta > 0)) throw Error(fmt::format("--beta must be > 0, got {:g}", o.beta));
  if (!(o.max_lag > 0)) throw Error(fmt::format("--max-lag must be > 0, got {:g}", o.max_lag));

  // Fail on an unusable output directory before spending time on the analysis.
  std::filesystem::path dir(a.output);
  refuse_existing_in(dir, {"fig0", "fig1"}, "figures", a.force, true);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw Error(fmt::format("{}: cannot create output directory ({})", a.output, ec ? ec.message() : "not a directory"));

  const auto sweep = analysis::analyze_files(a.files, o, false, [&](const std::string& line) {
                       if (!a.quiet) fmt::print(stderr, "{}\n", line);  // progress
                     }).sweep;
  auto plans = render::figures::plan_figures(sweep);

  // Everything scales with the width; --scale enlarges text, lines and markers on top.
  render::plot::RenderOptions ro;
  const double k = a.width / 1200.0;
  ro.width = a.width;
  ro.map_panel_width = static_cast<int>(600 * k);
  ro.font_px *= k * a.scale;
  ro.line_px *= k * a.scale;
  ro.marker_px *= k * a.scale;

  const auto start = std::chrono::steady_clock::now();
  auto written = render::figures::write_figures(plans, dir, ro, format);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (a.json) {
    nlohmann::json j;
    j["output"] = a.output;
    j["seconds"] = secs;
    j["figures"] = nlohmann::json::array();
    for (const auto& w : written)
      j["figures"].push_back({{"number", w.number}, {"file", w.image.string()}, {"csv", w.csv.string()},
                              {"width", w.width}, {"height", w.height}});
    j["skipped"] = nlohmann::json::array();
    for (const auto& p : plans)
      if (!p.figure) j["skipped"].push_back({{"number", p.number}, {"name", p.name}, {"reason", p.skipped}});
    fmt::print("{}\n", j.dump(2));
    return;
  }
  for (const auto& w : written)
    if (!a.quiet) fmt::print("  fig {:2d}  {}  ({}x{}) + .csv\n", w.number, w.image.string(), w.width, w.height);
  int skipped = 0;
  for (const auto& p : plans)
    if (!p.figure) {
      ++skipped;
      fmt::print("  fig {:2d}  skipped ({}): {}\n", p.number, p.name, p.skipped);
    }
  fmt::print("{} figures written to {} in {:.1f} s{}\n", written.size(), a.output, secs,
             skipped ? fmt::format(", {} skipped", skipped) : "");
}

}  // namespace

void add_figures_command(CLI::App& app) {
  auto args = std::make_shared<FiguresArgs>();
  auto* cmd = app.add_subcommand("figures", "PNG, SVG or PDF panels (+ CSV of the plotted data) of the paper's 13 figures");
  cmd->add_option("runs", args->files,
                  "Run files (H5MD, from `hopper run`) or directories of `hopper analyze` tables; several openings "
                  "for the sweep figures")
      ->required();
  cmd->add_option("-o,--output", args->output, "Output directory for figNN_*.png|svg|pdf and figNN_*.csv")->required();
  cmd->add_option("--width", args->width, "Width of a line-plot figure [px]; fonts and lines scale with it")
      ->capture_default_str();
  cmd->add_option("--scale", args->scale, "Extra factor on text, line and marker sizes")->capture_default_str();
  cmd->add_option("--format", args->format,
                  "png (raster), svg or pdf (vector: text as text, maps' colour bands as embedded images)")
      ->check(CLI::IsMember({"png", "svg", "pdf"}, CLI::ignore_case))
      ->capture_default_str();
  cmd->add_flag("--force", args->force, "Replace the figures (figNN_*) of an earlier call in the output directory");
  cmd->add_flag("-q,--quiet", args->quiet, "Print only skipped figures and where the figures went");
  cmd->add_flag("--json", args->json, "Print the written and skipped figures as JSON on stdout");
  args->analysis.add_to(cmd);
  cmd->callback([args] { run_figures(*args); });
}

}  // namespace hopperflow::app
