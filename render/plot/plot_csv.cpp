#include "render/plot/plot_csv.h"

#include <fmt/core.h>

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "render/image.h"
#include "render/plot/rich_text.h"

namespace hopperflow::render::plot {
namespace {

bool plottable(Scale s, double v) { return std::isfinite(v) && (s == Scale::Linear || v > 0); }

// Quotes a CSV cell when it holds a separator or a quote.
std::string cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string panel_name(const Axes& ax, std::size_t i) {
  std::string tag = plain_text(ax.tag);
  std::string out;
  for (char c : tag)
    if (c != '(' && c != ')') out += c;
  return out.empty() ? std::to_string(i + 1) : out;
}

}  // namespace

std::string figure_csv(const Figure& fig) {
  std::string out = fmt::format("# figure: {}\n", fig.name);
  for (const auto& n : fig.notes) out += fmt::format("# {}\n", n);
  bool maps = false;
  for (const auto& ax : fig.panels) maps = maps || ax.map.has_value();
  for (std::size_t i = 0; i < fig.panels.size(); ++i) {
    const Axes& ax = fig.panels[i];
    out += fmt::format("# panel {}: x = {}, y = {}{}\n", panel_name(ax, i), plain_text(ax.x.label),
                       plain_text(ax.y.label), ax.map ? ", value = " + plain_text(ax.map->colorbar_label) : "");
  }
  out += maps ? "panel,field,x,y,value\n" : "panel,series,kind,x,y,yerr\n";
  for (std::size_t i = 0; i < fig.panels.size(); ++i) {
    const Axes& ax = fig.panels[i];
    std::string panel = panel_name(ax, i);
    if (ax.map) {
      const Map& m = *ax.map;
      double dx = (m.x1 - m.x0) / m.nx, dy = (m.y1 - m.y0) / m.ny;
      for (int iy = 0; iy < m.ny; ++iy)
        for (int ix = 0; ix < m.nx; ++ix) {
          double v = m.values[static_cast<std::size_t>(iy) * m.nx + ix];
          if (!std::isfinite(v)) continue;
          out += fmt::format("{},{},{},{},{}\n", panel, cell(m.field), m.x0 + (ix + 0.5) * dx, m.y0 + (iy + 0.5) * dy,
                             v);
        }
      continue;
    }
    for (std::size_t s = 0; s < ax.series.size(); ++s) {
      const Series& se = ax.series[s];
      std::string name = !se.csv_name.empty() ? se.csv_name : !se.label.empty() ? plain_text(se.label)
                                                                                   : fmt::format("series{}", s + 1);
      const char* kind = se.kind == SeriesKind::Fit ? "fit" : "data";
      std::size_t n = std::min(se.x.size(), se.y.size());
      for (std::size_t k = 0; k < n; ++k) {
        if (!plottable(ax.x.scale, se.x[k]) || !plottable(ax.y.scale, se.y[k])) continue;
        std::string err = k < se.yerr.size() && std::isfinite(se.yerr[k]) ? fmt::format("{}", se.yerr[k]) : "";
        out += fmt::format("{},{},{},{},{},{}\n", panel, cell(name), kind, se.x[k], se.y[k], err);
      }
    }
  }
  return out;
}

void write_text_atomic(const std::filesystem::path& path, const std::string& text) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw Error(fmt::format("{}: cannot open for writing", tmp.string()));
    bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) throw Error(fmt::format("{}: write failed (disk full?)", path.string()));
  });
}

}  // namespace hopperflow::render::plot
