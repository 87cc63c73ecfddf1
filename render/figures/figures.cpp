#include "render/figures/figures.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <system_error>

#include "core/error.h"
#include "render/figures/figure_builders.h"
#include "render/plot/plot_csv.h"

namespace hopperflow::render::figures {
namespace detail {

using analysis::Quantity;

std::string symbol(Quantity q) {
  switch (q) {
    case Quantity::vx: return "v_x";
    case Quantity::vy: return "v_y";
    case Quantity::sxx: return "σ_{xx}";
    case Quantity::sxy: return "σ_{xy}";
    case Quantity::syy: return "σ_{yy}";
  }
  return "?";
}

std::string correlation_label(Quantity q, const char* arg) {
  return fmt::format("⟨{0}({1}){0}(0)⟩", symbol(q), arg);
}

FigurePlan skipped(int number, std::string name, std::string caption, std::string why) {
  FigurePlan p;
  p.number = number;
  p.name = std::move(name);
  p.caption = std::move(caption);
  p.skipped = std::move(why);
  return p;
}

std::vector<FlowGroup> flow_groups(const analysis::SweepAnalysis& sweep) {
  std::vector<FlowGroup> groups;
  if (!sweep.ensembles.empty()) {
    for (const auto& e : sweep.ensembles) {
      FlowGroup g;
      g.opening = e.opening;
      g.v_flow = e.v_flow;
      g.ensemble = &e;
      for (std::size_t i : e.members)
        if (i < sweep.runs.size()) g.runs.push_back(&sweep.runs[i]);
      if (!g.runs.empty()) groups.push_back(std::move(g));
    }
  } else {
    for (const auto& r : sweep.runs) {
      FlowGroup g;
      g.opening = r.opening;
      g.v_flow = r.v_flow;
      g.runs.push_back(&r);
      groups.push_back(std::move(g));
    }
  }
  for (auto& g : groups) {
    if (g.v_flow.available()) {
      g.label = fmt::format("v_{{flow}} = {:.2f} {}", g.v_flow.value, kSpeedUnit);
      g.name = fmt::format("v_flow={:.4g}", g.v_flow.value);
    } else {
      g.label = fmt::format("A = {:.3g} d", g.opening);
      g.name = fmt::format("A={:.4g}", g.opening);
    }
  }
  // Fastest flow first; groups without a flow speed last.
  std::stable_sort(groups.begin(), groups.end(), [](const FlowGroup& a, const FlowGroup& b) {
    double va = a.v_flow.available() ? a.v_flow.value : -1, vb = b.v_flow.available() ? b.v_flow.value : -1;
    return va > vb;
  });
  return groups;
}

namespace {

// Mean over curves sharing x; standard error across them, or the single curve's own errors.
Curve mean_curve(const std::vector<Curve>& curves) {
  if (curves.empty()) return {};
  const Curve& first = curves.front();
  bool same_x = std::all_of(curves.begin(), curves.end(), [&](const Curve& c) { return c.x == first.x; });
  if (curves.size() == 1 || !same_x) return first;
  Curve out;
  out.x = first.x;
  std::size_t n = curves.size();
  for (std::size_t k = 0; k < first.x.size(); ++k) {
    double sum = 0, sum2 = 0;
    for (const auto& c : curves) sum += c.y[k], sum2 += c.y[k] * c.y[k];
    double mean = sum / n;
    double var = std::max(0.0, (sum2 - n * mean * mean) / (n - 1));
    out.y.push_back(mean);
    out.err.push_back(std::sqrt(var / n));
  }
  return out;
}

Curve from_arrays(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& err) {
  Curve c;
  std::size_t n = std::min(x.size(), y.size());
  c.x.assign(x.begin(), x.begin() + n);
  c.y.assign(y.begin(), y.begin() + n);
  c.err = err.size() == n ? err : std::vector<double>(n, analysis::kNaN);
  return c;
}

}  // namespace

Curve autocorrelation_curve(const FlowGroup& g, Quantity q) {
  std::vector<Curve> curves;
  for (const auto* r : g.runs)
    if (const auto* a = r->autocorr(q); a && !a->lag.empty()) curves.push_back(from_arrays(a->lag, a->C, a->C_err));
  return mean_curve(curves);
}

Curve spatial_curve(const FlowGroup& g, Quantity q, analysis::Axis axis) {
  std::vector<Curve> curves;
  for (const auto* r : g.runs)
    if (const auto* s = r->space(q, axis); s && !s->separation.empty())
      curves.push_back(from_arrays(s->separation, s->C, s->C_err));
  return mean_curve(curves);
}

}  // namespace detail

std::vector<FigurePlan> plan_figures(const analysis::SweepAnalysis& sweep) {
  using analysis::Quantity;
  using namespace detail;
  auto groups = flow_groups(sweep);
  std::vector<FigurePlan> plans;
  plans.push_back(velocity_maps(groups));
  plans.push_back(stress_maps(groups));
  plans.push_back(momentum_balance(groups));
  plans.push_back(autocorrelation_figure(4, groups, Quantity::vx));
  plans.push_back(autocorrelation_figure(5, groups, Quantity::vy));
  plans.push_back(autocorrelation_figure(6, groups, Quantity::sxy));
  plans.push_back(tau_vs_inverse_flow(sweep, groups));
  plans.push_back(spatial_figure(8, groups, Quantity::vy));
  plans.push_back(vx_vy_spatial(groups));
  plans.push_back(spatial_figure(10, groups, Quantity::syy));
  plans.push_back(lambda_vs_inverse_flow(groups));
  plans.push_back(vy_correlation_scaled(groups));
  plans.push_back(power_laws(sweep, groups));
  // Runs, but none flowing: say why rather than "no fields" thirteen times.
  if (groups.empty() && !sweep.runs.empty())
    for (auto& p : plans)
      if (!p.skipped.empty())
        p.skipped = fmt::format("every run clogged ({} of {}), so no flow to draw; --keep-clogged draws them anyway",
                                sweep.runs.size(), sweep.runs.size());
  return plans;
}

std::vector<WrittenFigure> write_figures(const std::vector<FigurePlan>& plans, const std::filesystem::path& dir,
                                         const plot::RenderOptions& options, plot::FileFormat format) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw Error(fmt::format("{}: cannot create output directory ({})", dir.string(),
                            ec ? ec.message() : "not a directory"));
  std::vector<WrittenFigure> written;
  for (const auto& plan : plans) {
    if (!plan.figure) continue;
    WrittenFigure w;
    w.number = plan.number;
    w.image = dir / (plan.name + "." + plot::file_extension(format));
    w.csv = dir / (plan.name + ".csv");
    auto size = plot::write_figure(*plan.figure, options, format, w.image,
                                   {{"figure", plan.name}, {"caption", plan.caption}, {"software", "hopperflow"}});
    w.width = size.width;
    w.height = size.height;
    plot::write_text_atomic(w.csv, plot::figure_csv(*plan.figure));
    written.push_back(w);
  }
  return written;
}

}  // namespace hopperflow::render::figures
