// analyze_sweep: ensembles over seeds, then fits across openings (paper
// Figs. 7, 11–13).
#include <fmt/core.h>

#include <algorithm>
#include <functional>
#include <cmath>
#include <optional>
#include <string>

#include "analysis/fit.h"
#include "analysis/results.h"

namespace hopperflow::analysis {
namespace {

// Mean of the members' values. Error, with two or more members: the larger
// of their standard error and the error their own errors give the mean,
// sqrt(sum sigma_i^2) / n. With few seeds the spread alone can come out far
// below either run's own uncertainty by chance (two runs of the paper's
// system at A = 8 agreed to 0.002 in v_flow, with block errors of 0.005 and
// 0.008), and the weighted fits across openings would then lean on that
// point. One member: its own error.
Value ensemble_value(const std::vector<Value>& v) {
  std::vector<double> ok;
  std::string note;
  double own2 = 0;  // sum of the members' squared errors (NaN if one has none)
  for (const auto& x : v) {
    if (x.available()) {
      ok.push_back(x.value);
      own2 += x.error * x.error;
    } else if (note.empty()) {
      note = x.note;
    }
  }
  if (ok.empty()) return {kNaN, kNaN, note.empty() ? "not available" : note};
  double m = 0;
  for (double x : ok) m += x;
  m /= ok.size();
  if (ok.size() == 1) {
    for (const auto& x : v)
      if (x.available()) return {m, x.error, {}};
  }
  double s2 = 0;
  for (double x : ok) s2 += (x - m) * (x - m);
  const double spread = std::sqrt(s2 / (ok.size() - 1) / ok.size());
  const double own = std::sqrt(own2) / ok.size();
  return {m, std::isfinite(own) ? std::max(spread, own) : spread, {}};
}

template <class Get>
Value over_members(const std::vector<RunAnalysis>& runs, const std::vector<std::size_t>& members, Get get) {
  if (members.empty()) return {kNaN, kNaN, "every run of this opening clogged"};
  std::vector<Value> v;
  for (auto i : members) v.push_back(get(runs[i]));
  return ensemble_value(v);
}

Value lambda_of(const RunAnalysis& r, Quantity q) {
  const auto* s = r.space(q, Axis::y);
  return s ? s->fixed_beta.lambda : Value{kNaN, kNaN, "no spatial correlation"};
}

// Collects (x, y, σy) of ensemble points where both are available.
struct Series {
  std::vector<double> x, y, sigma;
  bool all_sigma = true;
  void add(double xv, const Value& yv) {
    if (!std::isfinite(xv) || !yv.available()) return;
    x.push_back(xv);
    y.push_back(yv.value);
    sigma.push_back(yv.error);
    if (!(yv.error > 0)) all_sigma = false;
  }
  std::span<const double> weights() const {
    return all_sigma ? std::span<const double>(sigma) : std::span<const double>();
  }
};

// The x where a weighted line through (x, y) crosses zero, with its error
// from the same line fitted about the mean x, where intercept and slope are
// uncorrelated, so plain propagation is exact to first order.
Value zero_of_line(const Series& v, std::string_view what) {
  double mean_x = 0;
  for (double a : v.x) mean_x += a;
  mean_x = v.x.empty() ? 0 : mean_x / v.x.size();
  std::vector<double> centred;
  for (double a : v.x) centred.push_back(a - mean_x);
  const Fit c = fit_polynomial(centred, v.y, v.weights(), 1);
  if (!c.converged || c.params[1] == 0) return {kNaN, kNaN, fmt::format("{} fit failed: {}", what, c.message)};
  // x0 = mean_x - m/s, σ² = (σm/s)² + (m σs/s²)².
  const double m = c.params[0], sl = c.params[1];
  return {mean_x - m / sl, std::hypot(c.errors[0] / sl, m * c.errors[1] / (sl * sl)), {}};
}

// The paper's region is where the time-averaged flow is uniform. If the dense
// column ends inside the chosen region (a dilute, accelerating zone above the
// pile), correlations mix two regimes: say so, with where it happens.
std::optional<std::string> region_uniformity_warning(const RunAnalysis& r) {
  const auto& m = r.fields;
  const auto& g = m.grid;
  if (m.phi.size() != g.size() || r.region.rows() < 2 || r.region.columns() < 1) return std::nullopt;
  double lo = 1e300, hi = -1e300, y_lo = 0;
  for (int iy = r.region.iy0; iy <= r.region.iy1; ++iy) {
    double sum = 0;
    for (int ix = r.region.ix0; ix <= r.region.ix1; ++ix) sum += m.phi[g.index(ix, iy)];
    const double row = sum / r.region.columns();
    if (row < lo) lo = row, y_lo = g.y_center(iy);
    hi = std::max(hi, row);
  }
  if (!(hi > 0) || lo >= 0.75 * hi) return std::nullopt;
  return fmt::format(
      "{}: the analysis region y in [{:g}, {:g}] is not uniform: the time-averaged area fraction drops from {:.2f} "
      "to {:.2f} (at y = {:g}); the dense column ends inside the region — choose --region-y within it",
      r.path, r.region.y0, r.region.y1, hi, lo, y_lo);
}

}  // namespace

SweepAnalysis analyze_sweep(std::vector<RunAnalysis> runs, bool keep_clogged) {
  AnalysisOptions o;
  o.keep_clogged = keep_clogged;
  return analyze_sweep(std::move(runs), o);
}

SweepAnalysis analyze_sweep(std::vector<RunAnalysis> runs, const AnalysisOptions& opt) {
  const bool keep_clogged = opt.keep_clogged;
  SweepAnalysis sw;
  std::stable_sort(runs.begin(), runs.end(), [](const RunAnalysis& a, const RunAnalysis& b) {
    return a.opening != b.opening ? a.opening < b.opening : a.seed < b.seed;
  });
  sw.runs = std::move(runs);
  const auto& R = sw.runs;

  for (const auto& r : R)
    if (auto w = region_uniformity_warning(r)) sw.warnings.push_back(*w);

  for (std::size_t i = 0; i < R.size(); ++i) {
    if (sw.ensembles.empty() || std::abs(R[i].opening - sw.ensembles.back().opening) > 1e-9) {
      sw.ensembles.emplace_back();
      sw.ensembles.back().opening = R[i].opening;
    }
    auto& e = sw.ensembles.back();
    std::vector<std::size_t> same = e.members;
    same.insert(same.end(), e.clogged.begin(), e.clogged.end());
    for (auto j : same) {
      if (R[j].seed == R[i].seed)
        sw.warnings.push_back(fmt::format("{} and {} have the same opening {:g} and seed {}: the same run twice?",
                                          R[j].path, R[i].path, R[i].opening, R[i].seed));
      if (R[j].scene_name != R[i].scene_name || R[j].tau != R[i].tau || R[j].funnel_angle != R[i].funnel_angle)
        sw.warnings.push_back(
            fmt::format("{} and {} are averaged as one ensemble (opening {:g}) but differ in "
                        "scene name, tau or funnel angle",
                        R[j].path, R[i].path, R[i].opening));
    }
    if (R[i].clogged()) {
      sw.warnings.push_back(fmt::format(
          "{}: clogged at t = {:.4g}: no disk left the hopper in the {:.4g} time units to the end of the run "
          "(the opening A = {:g} blocked, e.g. by an arch); {}",
          R[i].path, R[i].clogged_at, R[i].t_end - R[i].clogged_at, R[i].opening,
          keep_clogged ? "kept in its ensemble (--keep-clogged)" : "left out of its ensemble (--keep-clogged keeps it)"));
      if (!keep_clogged) {
        e.clogged.push_back(i);
        continue;
      }
    }
    e.members.push_back(i);
  }

  for (auto& e : sw.ensembles) {
    e.v_flow = over_members(R, e.members, [](const RunAnalysis& r) { return r.v_flow; });
    e.flux = over_members(R, e.members, [](const RunAnalysis& r) { return r.flux; });
    if (e.v_flow.available() && e.v_flow.value > 0)
      e.inv_v_flow = {1.0 / e.v_flow.value, e.v_flow.error / (e.v_flow.value * e.v_flow.value), {}};
    else
      e.inv_v_flow = {kNaN, kNaN, "v_flow not positive"};
    for (std::size_t q = 0; q < kQuantities.size(); ++q) {
      const Quantity Q = kQuantities[q];
      e.tau_01[q] = over_members(R, e.members, [Q](const RunAnalysis& r) {
        const auto* a = r.autocorr(Q);
        return a ? a->tau_01 : Value{kNaN, kNaN, "no autocorrelation"};
      });
      e.lambda_y[q] = over_members(R, e.members, [Q](const RunAnalysis& r) { return lambda_of(r, Q); });
      e.lambda_04_y[q] = over_members(R, e.members, [Q](const RunAnalysis& r) {
        const auto* s = r.space(Q, Axis::y);
        return s ? s->lambda_04 : Value{kNaN, kNaN, "no spatial correlation"};
      });
      e.lambda_free_y[q] = over_members(R, e.members, [Q](const RunAnalysis& r) {
        const auto* s = r.space(Q, Axis::y);
        return s ? s->free_beta.lambda : Value{kNaN, kNaN, "no spatial correlation"};
      });
      e.beta_free_y[q] = over_members(R, e.members, [Q](const RunAnalysis& r) {
        const auto* s = r.space(Q, Axis::y);
        return s ? s->free_beta.beta : Value{kNaN, kNaN, "no spatial correlation"};
      });
    }
    e.y_s = over_members(R, e.members, [](const RunAnalysis& r) {
      const auto* s = r.space(Quantity::vy, Axis::y);
      return s ? s->y_1e : Value{kNaN, kNaN, "no spatial correlation"};
    });
    e.dx_sxy = over_members(R, e.members, [](const RunAnalysis& r) { return r.momentum.dx_sxy; });
    e.dy_syy = over_members(R, e.members, [](const RunAnalysis& r) { return r.momentum.dy_syy; });
    e.weight_density = over_members(R, e.members, [](const RunAnalysis& r) { return r.momentum.weight_density; });
  }

  // v_flow = c0 + c1 A and A0 = -c0/c1.
  Series v;
  for (const auto& e : sw.ensembles) v.add(e.opening, e.v_flow);
  sw.v_flow_linear = fit_polynomial(v.x, v.y, v.weights(), 1);
  sw.A0 = zero_of_line(v, "v_flow(A)");

  for (std::size_t q = 0; q < kQuantities.size(); ++q) {
    Series t;
    for (const auto& e : sw.ensembles) t.add(e.inv_v_flow.value, e.tau_01[q]);
    sw.tau_vs_inv_v.push_back({kQuantities[q], fit_polynomial(t.x, t.y, t.weights(), 2)});
    sw.tau_vs_inv_v.back().fit.names = {"a", "b", "c"};
  }

  // The paper's window: the `window_count` slowest flows from window_v_min up
  // (v_flow within one error of it or above).
  std::vector<const EnsemblePoint*> slow;
  for (const auto& e : sw.ensembles)
    if (e.v_flow.available() && e.v_flow.value + (std::isfinite(e.v_flow.error) ? e.v_flow.error : 0) >= opt.window_v_min)
      slow.push_back(&e);
  std::stable_sort(slow.begin(), slow.end(),
                   [](const EnsemblePoint* a, const EnsemblePoint* b) { return a->v_flow.value < b->v_flow.value; });
  if (slow.size() > static_cast<std::size_t>(std::max(0, opt.window_count))) slow.resize(std::max(0, opt.window_count));
  for (const auto* e : slow) sw.window_openings.push_back(e->opening);
  std::sort(sw.window_openings.begin(), sw.window_openings.end());
  auto in_window = [&](const EnsemblePoint& e) {
    return std::find(sw.window_openings.begin(), sw.window_openings.end(), e.opening) != sw.window_openings.end();
  };
  {
    Series w;
    for (const auto& e : sw.ensembles)
      if (in_window(e)) w.add(e.opening, e.v_flow);
    sw.A0_window = zero_of_line(w, "v_flow(A) over the window");
  }

  // Crossover of the two gradients: D(A) = ∂yσyy − ∂xσxy = (−∂xσxy) − (−∂yσyy).
  {
    Series d;
    for (const auto& e : sw.ensembles)
      if (e.dx_sxy.available() && e.dy_syy.available())
        d.add(e.opening, {e.dy_syy.value - e.dx_sxy.value, std::hypot(e.dx_sxy.error, e.dy_syy.error), {}});
    sw.crossover_A = zero_of_line(d, "(dy_syy - dx_sxy)(A)");
    if (sw.crossover_A.available() && !d.x.empty()) {
      const auto [lo, hi] = std::minmax_element(d.x.begin(), d.x.end());
      if (sw.crossover_A.value < *lo || sw.crossover_A.value > *hi)
        sw.crossover_A.note = fmt::format("extrapolated: outside the measured openings {:g}..{:g}", *lo, *hi);
    }
  }

  // Power laws against A - A0; the A0 error (fitted A0 only) enters the
  // exponent error by refitting at A0 ± σ(A0) and adding half the spread in
  // quadrature.
  auto power_law = [&](const Value& a0, bool window, auto get) {
    if (!a0.available()) {
      Fit f = fit_power_law({}, {}, {});
      f.message = "A0 not available: " + a0.note;
      return std::pair{f, std::vector<double>{}};
    }
    auto fit_at = [&](double a, std::vector<double>* used) {
      Series s;
      for (const auto& e : sw.ensembles)
        if (!window || in_window(e)) {
          const std::size_t before = s.x.size();
          s.add(e.opening - a, get(e));
          if (used && s.x.size() > before) used->push_back(e.opening);
        }
      return fit_power_law(s.x, s.y, s.weights());
    };
    std::vector<double> used;
    Fit f = fit_at(a0.value, &used);
    if (f.converged && a0.error > 0) {
      const Fit lo = fit_at(a0.value - a0.error, nullptr), hi = fit_at(a0.value + a0.error, nullptr);
      if (lo.converged && hi.converged) {
        f.errors[1] = std::hypot(f.errors[1], 0.5 * std::abs(hi.params[1] - lo.params[1]));
      } else {
        f.errors[1] = kNaN;
        f.message += "; exponent error unknown (A0 ± error leaves too few points)";
      }
    }
    return std::pair{f, used};
  };
  const auto iq = [](Quantity q) { return static_cast<std::size_t>(q); };
  using Getter = std::function<Value(const EnsemblePoint&)>;
  struct Law {
    const char* quantity;
    const char* method;
    Getter get;
  };
  const std::vector<Law> laws = {
      {"lambda_vy", "fit_fixed_beta", [&](const EnsemblePoint& e) { return e.lambda_y[iq(Quantity::vy)]; }},
      {"lambda_syy", "fit_fixed_beta", [&](const EnsemblePoint& e) { return e.lambda_y[iq(Quantity::syy)]; }},
      {"tau_sxy", "crossing_0.1", [&](const EnsemblePoint& e) { return e.tau_01[iq(Quantity::sxy)]; }},
      {"lambda_vy", "fit_free_beta", [&](const EnsemblePoint& e) { return e.lambda_free_y[iq(Quantity::vy)]; }},
      {"lambda_syy", "fit_free_beta", [&](const EnsemblePoint& e) { return e.lambda_free_y[iq(Quantity::syy)]; }},
      {"lambda_vy", "crossing_0.4", [&](const EnsemblePoint& e) { return e.lambda_04_y[iq(Quantity::vy)]; }},
      {"lambda_syy", "crossing_0.4", [&](const EnsemblePoint& e) { return e.lambda_04_y[iq(Quantity::syy)]; }},
  };
  const Value fixed{opt.fixed_a0, 0.0, {}};
  for (const bool window : {false, true})
    for (const bool fitted : {true, false})
      for (std::size_t k = 0; k < laws.size(); ++k) {
        const Value& a0 = fitted ? (window ? sw.A0_window : sw.A0) : fixed;
        auto [f, used] = power_law(a0, window, laws[k].get);
        if (k < 3 && fitted && !window) sw.power_laws.push_back({laws[k].quantity, f});
        sw.power_law_variants.push_back({laws[k].quantity, laws[k].method, fitted ? "fitted" : "fixed",
                                         window ? "paper" : "all", a0, std::move(used), std::move(f)});
      }
  return sw;
}

}  // namespace hopperflow::analysis
