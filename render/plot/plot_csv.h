#pragma once
// CSV of exactly what a Figure plots, written beside its PNG.
//
// Line panels:  panel,series,kind,x,y,yerr   (kind = data | fit; yerr empty if none)
// Map panels:   panel,field,x,y,value        (x, y = box centre; NaN boxes omitted)
// Leading '#' lines name the figure, the axes (plain text) and the figure notes.
#include <filesystem>
#include <string>

#include "render/plot/figure.h"

namespace hopperflow::render::plot {

// The CSV text of `fig`; only points a log axis can show are included.
//
//   std::string text = figure_csv(fig);
std::string figure_csv(const Figure& fig);

// Writes `text` to `path` through a temporary file renamed into place, so a
// failed write leaves no half-written file. Throws hopperflow::Error naming
// the path.
//
//   write_text_atomic("figs/fig04.csv", figure_csv(fig));
void write_text_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace hopperflow::render::plot
