#pragma once
// Internals of render/figures: one builder per paper figure and the functions
// they share (grouping runs by flow rate, averaging curves of an ensemble).
#include <cmath>
#include <string>
#include <vector>

#include "analysis/results.h"
#include "render/figures/figures.h"

namespace hopperflow::render::figures::detail {

// The runs at one opening, labelled by their flow speed; fastest first in
// flow_groups() (the paper's "from fast to slow flow").
struct FlowGroup {
  double opening = analysis::kNaN;
  analysis::Value v_flow;
  std::vector<const analysis::RunAnalysis*> runs;
  const analysis::EnsemblePoint* ensemble = nullptr;  // null if the sweep has no ensembles
  std::string label;  // legend text with unit, e.g. "v_{flow} = 0.60 √(gd)"
  std::string name;   // CSV name, e.g. "v_flow=0.60"
};
std::vector<FlowGroup> flow_groups(const analysis::SweepAnalysis& sweep);

// x, y and one-sigma errors of a curve; the mean over the group's runs when
// they share the x values (error = standard error), else the first run's curve.
struct Curve {
  std::vector<double> x, y, err;
};
Curve autocorrelation_curve(const FlowGroup& g, analysis::Quantity q);
Curve spatial_curve(const FlowGroup& g, analysis::Quantity q, analysis::Axis axis);

// The length y_s that Fig. 12 scales separations by, and where it came from:
// the 1/e crossing of C(y) inside the region (the definition); for a curve
// that stays above 1/e, the fixed-β fit's λ (exp[-(y/λ)^β] = 1/e at y = λ);
// without a converged fit the 0.4 crossing; else the largest separation.
enum class ScalingSource { Crossing, Fit, Crossing04, Range };
struct ScalingLength {
  double value = analysis::kNaN;  // [d]
  ScalingSource source = ScalingSource::Crossing;
};
ScalingLength scaling_length(const FlowGroup& g);

// Symbols and units shared by the figures.
std::string symbol(analysis::Quantity q);  // "v_x", "σ_{xy}", ...
std::string correlation_label(analysis::Quantity q, const char* arg);  // "⟨v_y(t)v_y(0)⟩" for arg "t"
// Speeds are in √(gd): particle diameters per simulation time unit √(d/g).
inline constexpr const char* kSpeedUnit = "√(gd)";
inline constexpr const char* kTimeLabel = "t  (√(d/g))";
inline constexpr const char* kInvFlowLabel = "1/v_{flow}  (1/√(gd))";

// A fitted curve f(x) sampled on [x0, x1] (log-spaced when `log`) as a fit
// series in the colour of `style`.
template <class F>
plot::Series fit_curve(F&& f, double x0, double x1, bool log, plot::Style style, std::string csv_name) {
  plot::Series s;
  s.kind = plot::SeriesKind::Fit;
  s.csv_name = std::move(csv_name);
  s.style = style;
  s.style.marker = plot::Marker::None;
  s.style.line = plot::Line::Solid;
  constexpr int kSamples = 80;
  for (int k = 0; k <= kSamples; ++k) {
    double t = static_cast<double>(k) / kSamples;
    double x = log ? x0 * std::pow(x1 / x0, t) : x0 + (x1 - x0) * t;
    s.x.push_back(x);
    s.y.push_back(f(x));
  }
  return s;
}

// A plan that was not drawn, with its reason.
FigurePlan skipped(int number, std::string name, std::string caption, std::string why);

FigurePlan velocity_maps(const std::vector<FlowGroup>& groups);                   // fig 1
FigurePlan stress_maps(const std::vector<FlowGroup>& groups);                     // fig 2
FigurePlan momentum_balance(const std::vector<FlowGroup>& groups);                // fig 3
FigurePlan autocorrelation_figure(int number, const std::vector<FlowGroup>& groups,
                                  analysis::Quantity q);                          // figs 4-6
FigurePlan tau_vs_inverse_flow(const analysis::SweepAnalysis& sweep,
                               const std::vector<FlowGroup>& groups);             // fig 7
FigurePlan spatial_figure(int number, const std::vector<FlowGroup>& groups,
                          analysis::Quantity q);                                  // figs 8, 10
FigurePlan vx_vy_spatial(const std::vector<FlowGroup>& groups);                   // fig 9
FigurePlan lambda_vs_inverse_flow(const std::vector<FlowGroup>& groups);          // fig 11
FigurePlan vy_correlation_scaled(const std::vector<FlowGroup>& groups);           // fig 12
FigurePlan power_laws(const analysis::SweepAnalysis& sweep,
                      const std::vector<FlowGroup>& groups);                      // fig 13

}  // namespace hopperflow::render::figures::detail
