// Figures 3, 7, 11 and 13: numbers per flow rate (sweep-only).
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "render/figures/figure_builders.h"

namespace hopperflow::render::figures::detail {
namespace {

using analysis::Quantity;
using analysis::Value;

constexpr std::size_t kMinGroups = 2;

std::string too_few(const std::vector<FlowGroup>& groups) {
  return fmt::format("needs runs at >= {} different openings (got {})", kMinGroups, groups.size());
}

// Points (x, value ± error) of the groups whose x and value are available.
plot::Series points(const std::vector<FlowGroup>& groups, double (*x_of)(const FlowGroup&),
                    Value (*value_of)(const FlowGroup&, int), int which, plot::Style style) {
  plot::Series s;
  s.style = style;
  for (const auto& g : groups) {
    double x = x_of(g);
    Value v = value_of(g, which);
    if (!std::isfinite(x) || !v.available()) continue;
    s.x.push_back(x);
    s.y.push_back(v.value);
    s.yerr.push_back(v.error);
  }
  return s;
}

double inv_v_flow(const FlowGroup& g) {
  if (g.ensemble && g.ensemble->inv_v_flow.available()) return g.ensemble->inv_v_flow.value;
  return g.v_flow.available() && g.v_flow.value > 0 ? 1.0 / g.v_flow.value : analysis::kNaN;
}
double v_flow(const FlowGroup& g) { return g.v_flow.value; }

Value ensemble_or_run_tau(const FlowGroup& g, int q) {
  if (g.ensemble) return g.ensemble->tau_01[q];
  const auto* a = g.runs.front()->autocorr(analysis::kQuantities[q]);
  return a ? a->tau_01 : Value{};
}
Value ensemble_or_run_lambda(const FlowGroup& g, int q) {
  if (g.ensemble) return g.ensemble->lambda_y[q];
  const auto* s = g.runs.front()->space(analysis::kQuantities[q], analysis::Axis::y);
  return s ? s->fixed_beta.lambda : Value{};
}

// Momentum balance terms, sign-flipped so that all support the weight (> 0).
Value balance_term(const FlowGroup& g, int which) {
  const auto& mb = g.runs.front()->momentum;
  auto neg = [](Value v) { return Value{-v.value, v.error, v.note}; };
  Value dx = g.ensemble ? g.ensemble->dx_sxy : mb.dx_sxy;
  Value dy = g.ensemble ? g.ensemble->dy_syy : mb.dy_syy;
  switch (which) {
    case 0: return neg(dx);
    case 1: return neg(dy);
    case 2: return {-(dx.value + dy.value), std::hypot(dx.error, dy.error), {}};
    default: return g.ensemble ? g.ensemble->weight_density : mb.weight_density;
  }
}

std::pair<double, double> x_range(const plot::Series& s) {
  auto [lo, hi] = std::minmax_element(s.x.begin(), s.x.end());
  return {*lo, *hi};
}

plot::Figure one_panel(std::string name, std::string xlabel, std::string ylabel, plot::Scale scale) {
  plot::Figure fig;
  fig.name = std::move(name);
  auto& ax = fig.panels.emplace_back();
  ax.x = {std::move(xlabel), scale, {}, {}};
  ax.y = {std::move(ylabel), scale, {}, {}};
  return fig;
}

}  // namespace

FigurePlan momentum_balance(const std::vector<FlowGroup>& groups) {
  const char* name = "fig03_momentum_balance";
  const char* caption = "−∂_xσ_xy, −∂_yσ_yy, their sum and the weight density ρg against flow rate";
  if (groups.size() < kMinGroups) return skipped(3, name, caption, too_few(groups));
  plot::Figure fig = one_panel(name, "v_{flow}  (√(gd))", "force density  (mg/d^{2})", plot::Scale::Linear);
  auto& ax = fig.panels.front();
  const char* labels[] = {"−∂_xσ_{xy}", "−∂_yσ_{yy}", "−(∂_xσ_{xy} + ∂_yσ_{yy})", "ρg"};
  const char* names[] = {"-dx_sxy", "-dy_syy", "-(dx_sxy+dy_syy)", "weight_density"};
  for (int k = 0; k < 4; ++k) {
    plot::Series s = points(groups, v_flow, balance_term, k, plot::marker_style(k, true));
    if (s.x.empty()) continue;
    s.label = labels[k];
    s.csv_name = names[k];
    if (k == 3) s.style.line = plot::Line::Dashed;
    ax.series.push_back(std::move(s));
  }
  if (ax.series.empty()) return skipped(3, name, caption, "no momentum-balance numbers in the analysis");
  fig.notes.push_back("collisional stress is compressive-positive, so the terms that support the weight are -d sigma");
  return {3, name, caption, std::move(fig), {}};
}

FigurePlan tau_vs_inverse_flow(const analysis::SweepAnalysis& sweep, const std::vector<FlowGroup>& groups) {
  const char* name = "fig07_tau_vs_inverse_flow";
  const char* caption = "time where each autocorrelation drops to 0.1 against 1/v_flow, quadratic fits";
  if (groups.size() < kMinGroups) return skipped(7, name, caption, too_few(groups));
  plot::Figure fig = one_panel(name, kInvFlowLabel, "τ  (√(d/g))", plot::Scale::Linear);
  auto& ax = fig.panels.front();
  std::vector<plot::Series> fits;
  for (int q = 0; q < 5; ++q) {
    Quantity quantity = analysis::kQuantities[q];
    plot::Series s = points(groups, inv_v_flow, ensemble_or_run_tau, q, plot::marker_style(q));
    if (s.x.empty()) {
      fig.notes.push_back(fmt::format("{}: no tau_0.1 available (left out)", analysis::name(quantity)));
      continue;
    }
    s.label = symbol(quantity);
    s.csv_name = std::string("tau_") + std::string(analysis::name(quantity));
    for (const auto& qf : sweep.tau_vs_inv_v) {
      if (qf.quantity != quantity || !qf.fit.converged || s.x.size() < 2) continue;
      double a = qf.fit.param("a").value, b = qf.fit.param("b").value, c = qf.fit.param("c").value;
      if (!std::isfinite(a + b + c)) continue;
      auto [x0, x1] = x_range(s);
      fits.push_back(fit_curve([&](double x) { return a + b * x + c * x * x; }, x0, x1, false, s.style,
                             "fit " + s.csv_name));
      fig.notes.push_back(fmt::format("{}: tau = {:.4g} + {:.4g} x + {:.4g} x^2, x = 1/v_flow", s.csv_name, a, b, c));
    }
    ax.series.push_back(std::move(s));
  }
  if (ax.series.empty()) return skipped(7, name, caption, "no autocorrelation times in the analysis");
  for (auto& f : fits) ax.series.push_back(std::move(f));
  return {7, name, caption, std::move(fig), {}};
}

FigurePlan lambda_vs_inverse_flow(const std::vector<FlowGroup>& groups) {
  const char* name = "fig11_lambda_vs_inverse_flow";
  const char* caption = "stretched-exponential length λ of the v_y and σ_yy spatial correlations against 1/v_flow";
  if (groups.size() < kMinGroups) return skipped(11, name, caption, too_few(groups));
  plot::Figure fig = one_panel(name, kInvFlowLabel, "λ  (d)", plot::Scale::Linear);
  auto& ax = fig.panels.front();
  int style = 0;
  for (Quantity q : {Quantity::vy, Quantity::syy}) {
    plot::Series s = points(groups, inv_v_flow, ensemble_or_run_lambda, static_cast<int>(q),
                            plot::marker_style(style++, true));
    if (s.x.empty()) continue;
    s.label = "λ from " + correlation_label(q, "y");
    s.csv_name = std::string("lambda_") + std::string(analysis::name(q));
    ax.series.push_back(std::move(s));
  }
  if (ax.series.empty()) return skipped(11, name, caption, "no fitted λ in the analysis");
  return {11, name, caption, std::move(fig), {}};
}

FigurePlan power_laws(const analysis::SweepAnalysis& sweep, const std::vector<FlowGroup>& groups) {
  const char* name = "fig13_power_laws";
  const char* caption = "λ (v_y, σ_yy) and τ (σ_xy) against A − A0 on log–log axes with power-law fits";
  if (groups.size() < kMinGroups) return skipped(13, name, caption, too_few(groups));
  if (!sweep.A0.available())
    return skipped(13, name, caption, "A0 (opening where v_flow extrapolates to 0) is not available: " + sweep.A0.note);
  double A0 = sweep.A0.value;
  plot::Figure fig = one_panel(name, "A − A_0  (d)", "λ  (d),   τ  (√(d/g))", plot::Scale::Log);
  auto& ax = fig.panels.front();
  fig.notes.push_back(fmt::format("A0 = {:.4g} d", A0));
  ax.legend_title = std::isfinite(sweep.A0.error) && sweep.A0.error > 0
                        ? fmt::format("A_0 = {:.2f} ± {:.2f} d", A0, sweep.A0.error)
                        : fmt::format("A_0 = {:.2f} d", A0);
  struct Item {
    const char* key;
    const char* label;
    Value (*value)(const FlowGroup&, int);
    Quantity q;
  };
  const Item items[] = {{"lambda_vy", "λ (v_y)", ensemble_or_run_lambda, Quantity::vy},
                        {"lambda_syy", "λ (σ_{yy})", ensemble_or_run_lambda, Quantity::syy},
                        {"tau_sxy", "τ (σ_{xy})", ensemble_or_run_tau, Quantity::sxy}};
  std::vector<plot::Series> fits;
  int style = 0;
  for (const auto& it : items) {
    plot::Series s;
    s.style = plot::marker_style(style++);
    for (const auto& g : groups) {
      Value v = it.value(g, static_cast<int>(it.q));
      double x = g.opening - A0;
      if (!(x > 0) || !v.available() || !(v.value > 0)) continue;
      s.x.push_back(x);
      s.y.push_back(v.value);
      s.yerr.push_back(v.error);
    }
    if (s.x.empty()) continue;
    s.csv_name = it.key;
    s.label = it.label;
    for (const auto& pl : sweep.power_laws) {
      if (pl.quantity != it.key || !pl.fit.converged) continue;
      analysis::Value c = pl.fit.param("prefactor"), p = pl.fit.param("exponent");
      if (!c.available() || !p.available()) continue;
      std::string exponent = fmt::format("{:.2f}", p.value);
      if (exponent[0] == '-') exponent.replace(0, 1, "\u2212");
      s.label += std::isfinite(p.error) && p.error > 0 ? fmt::format(",  exponent {} ± {:.2f}", exponent, p.error)
                                                       : fmt::format(",  exponent {}", exponent);
      auto [x0, x1] = x_range(s);
      fits.push_back(fit_curve([&](double x) { return c.value * std::pow(x, p.value); }, x0, x1, true, s.style,
                             std::string("fit ") + it.key));
      fig.notes.push_back(fmt::format("{}: {:.4g} (A - A0)^{:.4g}", it.key, c.value, p.value));
    }
    ax.series.push_back(std::move(s));
  }
  if (ax.series.empty()) return skipped(13, name, caption, "no positive λ or τ with A > A0 in the analysis");
  for (auto& f : fits) ax.series.push_back(std::move(f));
  return {13, name, caption, std::move(fig), {}};
}

}  // namespace hopperflow::render::figures::detail
