#pragma once
// The paper's 13 figures built from analysis results (never from engine
// internals): each becomes a plot::Figure (or a reason it was skipped), then
// a PNG, SVG or PDF and a CSV of exactly the plotted numbers.
//
//   auto plans = figures::plan_figures(sweep);
//   for (const auto& w : figures::write_figures(plans, "figs", {})) fmt::print("{}\n", w.image.string());
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/results.h"
#include "render/plot/figure.h"
#include "render/plot/figure_file.h"

namespace hopperflow::render::figures {

struct FigurePlan {
  int number = 0;       // paper figure number, 1..13
  std::string name;     // file stem, e.g. "fig04_vx_autocorrelation"
  std::string caption;  // one line: what is plotted
  std::optional<plot::Figure> figure;
  std::string skipped;  // why there is no figure (empty if figure is set)
};

// All 13 figures in order. Sweep-only figures (3, 7, 11, 13: against flow
// rate or A − A₀) are skipped with a reason when the runs cover fewer than two
// openings; curves whose numbers are not available (NaN) are left out and
// named in the figure notes.
//
//   auto plans = plan_figures(analysis::analyze_sweep(std::move(runs)));
std::vector<FigurePlan> plan_figures(const analysis::SweepAnalysis& sweep);

struct WrittenFigure {
  int number = 0;
  std::filesystem::path image, csv;  // <name>.png|svg|pdf and <name>.csv
  int width = 0, height = 0;         // layout pixels (the PNG's size)
};

// Renders every planned figure to `dir`/<name>.<png|svg|pdf> (atomically) and
// writes `dir`/<name>.csv beside it. Throws hopperflow::Error if `dir` cannot
// be created or written.
std::vector<WrittenFigure> write_figures(const std::vector<FigurePlan>& plans, const std::filesystem::path& dir,
                                         const plot::RenderOptions& options,
                                         plot::FileFormat format = plot::FileFormat::Png);

}  // namespace hopperflow::render::figures
