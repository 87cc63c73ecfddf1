// Figures 4–6, 8–10 and 12: one correlation curve per flow rate.
#include <fmt/core.h>

#include <cmath>

#include "render/figures/figure_builders.h"

namespace hopperflow::render::figures::detail {
namespace {

using analysis::Axis;
using analysis::Quantity;

// λ and β of the fixed-β stretched-exponential fit of a group (ensemble λ if there is one).
bool group_fit(const FlowGroup& g, Quantity q, double& lambda, double& beta) {
  const auto* s = g.runs.front()->space(q, Axis::y);
  if (!s || !s->fixed_beta.converged || !s->fixed_beta.beta.available()) return false;
  beta = s->fixed_beta.beta.value;
  lambda = s->fixed_beta.lambda.value;
  if (g.ensemble && g.ensemble->lambda_y[static_cast<int>(q)].available())
    lambda = g.ensemble->lambda_y[static_cast<int>(q)].value;
  return std::isfinite(lambda) && lambda > 0;
}

plot::Figure correlation_figure(std::string name, std::string xlabel, std::string ylabel, plot::Scale xscale) {
  plot::Figure fig;
  fig.name = std::move(name);
  auto& ax = fig.panels.emplace_back();
  ax.x.label = std::move(xlabel);
  ax.x.scale = xscale;
  ax.y.label = std::move(ylabel);
  return fig;
}

void note_missing(plot::Figure& fig, const FlowGroup& g, const std::string& what) {
  fig.notes.push_back(fmt::format("{}: no {} (left out)", g.name, what));
}

}  // namespace

FigurePlan autocorrelation_figure(int number, const std::vector<FlowGroup>& groups, Quantity q) {
  std::string name = fmt::format("fig{:02d}_{}_autocorrelation", number, analysis::name(q));
  std::string caption = fmt::format("autocorrelation of {} against log time, one curve per flow rate",
                                    analysis::name(q));
  plot::Figure fig = correlation_figure(name, kTimeLabel, correlation_label(q, "t"), plot::Scale::Log);
  auto& ax = fig.panels.front();
  for (std::size_t i = 0; i < groups.size(); ++i) {
    Curve c = autocorrelation_curve(groups[i], q);
    plot::Series s;
    for (std::size_t k = 0; k < c.x.size(); ++k)
      if (c.x[k] > 0) {  // lag 0 has no place on a log axis
        s.x.push_back(c.x[k]);
        s.y.push_back(c.y[k]);
        s.yerr.push_back(k < c.err.size() ? c.err[k] : analysis::kNaN);
      }
    s.error_band = true;  // hundreds of lags: a band reads better than bars
    if (s.x.empty()) {
      note_missing(fig, groups[i], "autocorrelation");
      continue;
    }
    s.label = groups[i].label;
    s.csv_name = groups[i].name;
    s.style = plot::line_style(static_cast<int>(i));
    ax.series.push_back(std::move(s));
  }
  if (ax.series.empty()) return skipped(number, name, caption, "no autocorrelation curves in the analysis");
  fig.notes.push_back("lag 0 (C = 1) is omitted: it has no place on the log time axis");
  fig.notes.push_back("shaded bands: one-sigma errors C_err of the curves");
  return {number, name, caption, std::move(fig), {}};
}

FigurePlan spatial_figure(int number, const std::vector<FlowGroup>& groups, Quantity q) {
  std::string name = fmt::format("fig{:02d}_{}_spatial_correlation", number, analysis::name(q));
  std::string caption = fmt::format("equal-time spatial correlation of {} against vertical separation, "
                                    "points, with stretched-exponential fits exp[-(y/λ)^β], lines",
                                    analysis::name(q));
  plot::Figure fig = correlation_figure(name, "y  (d)", correlation_label(q, "y"), plot::Scale::Linear);
  auto& ax = fig.panels.front();
  std::vector<plot::Series> fits;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    Curve c = spatial_curve(groups[i], q, Axis::y);
    if (c.x.empty()) {
      note_missing(fig, groups[i], "spatial correlation");
      continue;
    }
    plot::Series s;
    s.label = groups[i].label;
    s.csv_name = groups[i].name;
    s.x = c.x;
    s.y = c.y;
    s.yerr = c.err;
    s.style = plot::marker_style(static_cast<int>(i));
    double lambda = 0, beta = 0;
    if (group_fit(groups[i], q, lambda, beta)) {
      auto stretched = [=](double y) { return std::exp(-std::pow(y / lambda, beta)); };
      fits.push_back(fit_curve(stretched, 0.0, c.x.back(), false, s.style, "fit " + groups[i].name));
      fig.notes.push_back(fmt::format("{}: fit lambda = {:.4g} d, beta = {:.3g}", groups[i].name, lambda, beta));
    } else {
      note_missing(fig, groups[i], "converged stretched-exponential fit");
    }
    ax.series.push_back(std::move(s));
  }
  if (ax.series.empty()) return skipped(number, name, caption, "no spatial correlation curves in the analysis");
  for (auto& f : fits) ax.series.push_back(std::move(f));
  return {number, name, caption, std::move(fig), {}};
}

FigurePlan vx_vy_spatial(const std::vector<FlowGroup>& groups) {
  const char* name = "fig09_vx_vy_spatial_correlation";
  const char* caption = "spatial correlations along y of v_y (lines and symbols) and v_x (dashed lines)";
  plot::Figure fig = correlation_figure(name, "y  (d)", "⟨v_i(y)v_i(0)⟩", plot::Scale::Linear);
  auto& ax = fig.panels.front();
  ax.title = "symbols: i = y,  dashed: i = x";
  std::vector<plot::Series> vx_lines;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    Curve vy = spatial_curve(groups[i], Quantity::vy, Axis::y);
    Curve vx = spatial_curve(groups[i], Quantity::vx, Axis::y);
    if (vy.x.empty() && vx.x.empty()) {
      note_missing(fig, groups[i], "velocity spatial correlations");
      continue;
    }
    if (!vy.x.empty()) {
      plot::Series s;
      s.label = groups[i].label, s.csv_name = "vy " + groups[i].name, s.x = vy.x, s.y = vy.y, s.yerr = vy.err;
      s.style = plot::marker_style(static_cast<int>(i), true);
      ax.series.push_back(std::move(s));
    }
    if (!vx.x.empty()) {
      plot::Series s;
      s.csv_name = "vx " + groups[i].name, s.x = vx.x, s.y = vx.y, s.yerr = vx.err;
      s.error_band = true;
      s.style = plot::line_style(static_cast<int>(i));
      s.style.line = plot::Line::Dashed;
      vx_lines.push_back(std::move(s));
    }
  }
  if (ax.series.empty() && vx_lines.empty())
    return skipped(9, name, caption, "no velocity spatial correlations in the analysis");
  for (auto& s : vx_lines) ax.series.push_back(std::move(s));
  return {9, name, caption, std::move(fig), {}};
}

ScalingLength scaling_length(const FlowGroup& g) {
  const auto* s = g.runs.front()->space(Quantity::vy, Axis::y);
  analysis::Value crossing = g.ensemble ? g.ensemble->y_s : s ? s->y_1e : analysis::Value{};
  if (crossing.available() && crossing.value > 0) return {crossing.value, ScalingSource::Crossing};
  // exp[-(y/λ)^β] is 1/e at y = λ: the fit carries the 1/e point past the region.
  double lambda = 0, beta = 0;
  if (group_fit(g, Quantity::vy, lambda, beta)) return {lambda, ScalingSource::Fit};
  analysis::Value y04 = g.ensemble ? g.ensemble->lambda_04_y[static_cast<int>(Quantity::vy)]
                                   : s ? s->lambda_04 : analysis::Value{};
  if (y04.available() && y04.value > 0) return {y04.value, ScalingSource::Crossing04};
  if (s && !s->separation.empty() && s->separation.back() > 0) return {s->separation.back(), ScalingSource::Range};
  return {analysis::kNaN, ScalingSource::Range};
}

namespace {
const char* legend_note(ScalingSource source) {
  switch (source) {
    case ScalingSource::Crossing: return "";
    case ScalingSource::Fit: return ",  y_s = λ of the fit";
    case ScalingSource::Crossing04: return ",  y_s = 0.4 crossing";
    case ScalingSource::Range: return ",  y_s = y range (lower bound)";
  }
  return "";
}
}  // namespace

FigurePlan vy_correlation_scaled(const std::vector<FlowGroup>& groups) {
  const char* name = "fig12_vy_correlation_scaled";
  const char* caption = "v_y spatial correlation against y / y_s(v_flow), y_s = separation where it drops to 1/e "
                        "(where it does not inside the region: the 1/e point λ of the stretched-exponential fit)";
  plot::Figure fig = correlation_figure(name, "y / y_s", correlation_label(Quantity::vy, "y"), plot::Scale::Linear);
  auto& ax = fig.panels.front();
  for (std::size_t i = 0; i < groups.size(); ++i) {
    Curve c = spatial_curve(groups[i], Quantity::vy, Axis::y);
    ScalingLength ys = c.x.empty() ? ScalingLength{} : scaling_length(groups[i]);
    if (c.x.empty() || !(ys.value > 0)) {
      note_missing(fig, groups[i], "v_y spatial correlation");
      continue;
    }
    plot::Series s;
    s.label = groups[i].label + legend_note(ys.source), s.csv_name = groups[i].name;
    for (std::size_t k = 0; k < c.x.size(); ++k) s.x.push_back(c.x[k] / ys.value), s.y.push_back(c.y[k]);
    s.yerr = c.err;
    s.style = plot::marker_style(static_cast<int>(i), true);
    ax.series.push_back(std::move(s));
    const char* how[] = {"1/e crossing", "lambda of the stretched-exponential fit (C stays above 1/e in the region)",
                         "0.4 crossing (C stays above 1/e, no converged fit)",
                         "largest separation, a lower bound (C stays above 0.4, no converged fit)"};
    fig.notes.push_back(fmt::format("{}: y_s = {:.4g} d from the {}", groups[i].name, ys.value,
                                    how[static_cast<int>(ys.source)]));
  }
  if (ax.series.empty()) return skipped(12, name, caption, "no v_y spatial correlation in the analysis");
  return {12, name, caption, std::move(fig), {}};
}

}  // namespace hopperflow::render::figures::detail
