// Figures 1 and 2: time-averaged velocity and stress maps of the whole hopper.
#include <fmt/core.h>

#include <cmath>
#include <filesystem>

#include "core/fields.h"
#include "core/funnel.h"
#include "render/figures/figure_builders.h"
#include "render/plot/rich_text.h"

namespace hopperflow::render::figures::detail {
namespace {

using analysis::RunAnalysis;

// The paper shows its maps for the slowest flow: the last group.
const RunAnalysis* map_run(const std::vector<FlowGroup>& groups) {
  for (auto it = groups.rbegin(); it != groups.rend(); ++it)
    for (const auto* r : it->runs)
      if (r->fields.grid.size() > 0 && r->fields.vy.size() == r->fields.grid.size()) return r;
  return nullptr;
}

// A map of field `f` (core/fields.h: CSV name, symbol, unit, symmetry, how it is averaged).
plot::Axes map_panel(const RunAnalysis& run, const std::vector<double>& values, const FieldInfo& f, std::string tag) {
  const FieldGrid& g = run.fields.grid;
  plot::Map m;
  m.nx = g.nx;
  m.ny = g.ny;
  m.x0 = 0;
  m.x1 = g.nx * g.box;
  m.y0 = 0;
  m.y1 = g.ny * g.box;
  m.field = std::string(f.name);
  m.colorbar_label = labelled(f);
  m.values = values;
  if (f.mean == FieldMean::per_disk)  // a mean velocity of no disks is no data
    for (std::size_t i = 0; i < m.values.size() && i < run.fields.count.size(); ++i)
      if (!(run.fields.count[i] > 0)) m.values[i] = analysis::kNaN;
  double lo = INFINITY, hi = -INFINITY;
  for (double v : m.values)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  // Diverging (symmetric about 0) for fields odd under the mirror; else when the data take both signs.
  double minority = std::min(std::abs(std::min(lo, 0.0)), std::abs(std::max(hi, 0.0)));
  double majority = std::max(std::abs(lo), std::abs(hi));
  m.diverging = f.mirror_odd || minority > 0.05 * majority;
  m.colormap = "viridis";
  m.levels = 14;
  const auto& reg = run.region;
  if (reg.ix1 >= reg.ix0 && reg.iy1 >= reg.iy0)
    m.outlines.push_back({reg.ix0 * g.box, reg.iy0 * g.box, (reg.ix1 + 1) * g.box, (reg.iy1 + 1) * g.box, ""});
  if (run.funnel_angle > 0) {  // the boxes under the walls hold no disks: draw the walls themselves
    SceneDesc s;
    s.width = g.width, s.height = g.height, s.opening = run.opening, s.funnel_angle = run.funnel_angle;
    for (const FunnelWall& w : funnel_walls(s)) m.walls.push_back({w.corner, w.top()});
  }
  plot::Axes ax;
  ax.x.label = "x  (d)";
  ax.y.label = "y  (d)";
  ax.tag = std::move(tag);
  ax.title = std::string(f.label);
  ax.map = std::move(m);
  return ax;
}

std::vector<std::string> map_notes(const RunAnalysis& run) {
  const auto& reg = run.region;
  return {fmt::format("run: {} (opening A = {}, v_flow = {:.4g}), {} frames averaged", run.path, run.opening,
                      run.v_flow.value, run.fields.frames),
          fmt::format("dashed rectangle: region of analysis, boxes x in [{}, {}], y in [{}, {}] (d)",
                      reg.ix0 * run.fields.grid.box, (reg.ix1 + 1) * run.fields.grid.box,
                      reg.iy0 * run.fields.grid.box, (reg.iy1 + 1) * run.fields.grid.box)};
}

// The title naming what the maps show: which run, its opening and flow rate, the time averaged over.
std::string map_title(const RunAnalysis& run) {
  std::string what = fmt::format("{}:  A = {:g} d", plot::escape_rich_text(std::filesystem::path(run.path).stem().string()),
                                 run.opening);
  if (run.v_flow.available()) what += fmt::format(",  v_{{flow}} = {:.2f} {}", run.v_flow.value, kSpeedUnit);
  if (std::isfinite(run.t_begin) && std::isfinite(run.t_end))
    what += fmt::format(",  mean over t = {:g}–{:g} √(d/g)", run.t_begin, run.t_end);
  return what;
}

}  // namespace

FigurePlan velocity_maps(const std::vector<FlowGroup>& groups) {
  const char* name = "fig01_velocity_maps";
  const char* caption = "time-averaged v_y (a) and v_x (b) over the whole hopper, region of analysis marked";
  const RunAnalysis* run = map_run(groups);
  if (!run) return skipped(1, name, caption, "no time-averaged velocity fields in the analysis");
  plot::Figure fig;
  fig.name = name;
  fig.panels.push_back(map_panel(*run, run->fields.vy, field_info(FieldId::vy), "(a)"));
  fig.panels.push_back(map_panel(*run, run->fields.vx, field_info(FieldId::vx), "(b)"));
  fig.notes = map_notes(*run);
  fig.title = map_title(*run);
  return {1, name, caption, std::move(fig), {}};
}

FigurePlan stress_maps(const std::vector<FlowGroup>& groups) {
  const char* name = "fig02_stress_maps";
  const char* caption = "time-averaged collisional stress σ_xx (a), σ_xy (b), σ_yy (c) over the whole hopper";
  const RunAnalysis* run = map_run(groups);
  if (!run || run->fields.sxx.size() != run->fields.grid.size())
    return skipped(2, name, caption, "no time-averaged stress fields in the analysis");
  plot::Figure fig;
  fig.name = name;
  fig.panels.push_back(map_panel(*run, run->fields.sxx, field_info(FieldId::sxx), "(a)"));
  fig.panels.push_back(map_panel(*run, run->fields.sxy, field_info(FieldId::sxy), "(b)"));
  fig.panels.push_back(map_panel(*run, run->fields.syy, field_info(FieldId::syy), "(c)"));
  fig.notes = map_notes(*run);
  fig.title = map_title(*run);
  return {2, name, caption, std::move(fig), {}};
}

}  // namespace hopperflow::render::figures::detail
