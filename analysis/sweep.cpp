// analyze_sweep: ensembles over seeds, then fits across openings (paper
// Figs. 7, 11–13).
#include <fmt/core.h>

#include <algorithm>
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
    }
    e.y_s = over_members(R, e.members, [](const RunAnalysis& r) {
      const auto* s = r.space(Quantity::vy, Axis::y);
      return s ? s->y_1e : Value{kNaN, kNaN, "no spatial correlation"};
    });
    e.dx_sxy = over_members(R, e.members, [](const RunAnalysis& r) { return r.momentum.dx_sxy; });
    e.dy_syy = over_members(R, e.members, [](const RunAnalysis& r) { return r.momentum.dy_syy; });
    e.weight_density = over_members(R, e.members, [](const RunAnalysis& r) { return r.momentum.weight_density; });
  }

  // v_flow = c0 + c1 A and A0 = -c0/c1. The error of A0 comes from the same
  // line fitted about the mean opening, where intercept and slope are
  // uncorrelated, so plain propagation is exact to first order.
  Series v;
  for (const auto& e : sw.ensembles) v.add(e.opening, e.v_flow);
  {
    double mean_a = 0;
    for (double a : v.x) mean_a += a;
    mean_a = v.x.empty() ? 0 : mean_a / v.x.size();
    std::vector<double> centred;
    for (double a : v.x) centred.push_back(a - mean_a);
    Fit c = fit_polynomial(centred, v.y, v.weights(), 1);
    Fit raw = fit_polynomial(v.x, v.y, v.weights(), 1);
    sw.v_flow_linear = raw;
    if (c.converged && c.params[1] != 0) {
      // With x centred the intercept m (v at mean A) and slope s are uncorrelated:
      // A0 = mean_A - m/s, σ² = (σm/s)² + (m σs/s²)².
      const double m = c.params[0], s = c.params[1];
      sw.A0 = {mean_a - m / s, std::hypot(c.errors[0] / s, m * c.errors[1] / (s * s)), {}};
    } else {
      sw.A0 = {kNaN, kNaN, fmt::format("v_flow(A) fit failed: {}", c.message)};
    }
  }

  for (std::size_t q = 0; q < kQuantities.size(); ++q) {
    Series t;
    for (const auto& e : sw.ensembles) t.add(e.inv_v_flow.value, e.tau_01[q]);
    sw.tau_vs_inv_v.push_back({kQuantities[q], fit_polynomial(t.x, t.y, t.weights(), 2)});
    sw.tau_vs_inv_v.back().fit.names = {"a", "b", "c"};
  }

  // Power laws against A - A0; the A0 error enters the exponent error by
  // refitting at A0 ± σ(A0) and adding half the spread in quadrature.
  auto power_law = [&](std::string name, auto get) {
    PowerLawFit p;
    p.quantity = std::move(name);
    if (!sw.A0.available()) {
      p.fit = fit_power_law({}, {}, {});
      p.fit.message = "A0 not available: " + sw.A0.note;
      sw.power_laws.push_back(std::move(p));
      return;
    }
    auto fit_at = [&](double a0) {
      Series s;
      for (const auto& e : sw.ensembles) s.add(e.opening - a0, get(e));
      return fit_power_law(s.x, s.y, s.weights());
    };
    p.fit = fit_at(sw.A0.value);
    if (p.fit.converged && sw.A0.error > 0) {
      const Fit lo = fit_at(sw.A0.value - sw.A0.error), hi = fit_at(sw.A0.value + sw.A0.error);
      if (lo.converged && hi.converged) {
        const double dp = 0.5 * std::abs(hi.params[1] - lo.params[1]);
        p.fit.errors[1] = std::hypot(p.fit.errors[1], dp);
      } else {
        p.fit.errors[1] = kNaN;
        p.fit.message += "; exponent error unknown (A0 ± error leaves too few points)";
      }
    }
    sw.power_laws.push_back(std::move(p));
  };
  const auto iq = [](Quantity q) { return static_cast<std::size_t>(q); };
  power_law("lambda_vy", [&](const EnsemblePoint& e) { return e.lambda_y[iq(Quantity::vy)]; });
  power_law("lambda_syy", [&](const EnsemblePoint& e) { return e.lambda_y[iq(Quantity::syy)]; });
  power_law("tau_sxy", [&](const EnsemblePoint& e) { return e.tau_01[iq(Quantity::sxy)]; });
  return sw;
}

}  // namespace hopperflow::analysis
