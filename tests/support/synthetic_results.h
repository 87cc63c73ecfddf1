#pragma once
// Synthetic analysis results with known shapes for the figure tests: openings
// A = 4..8 with v_flow = 0.33 (A − 2.2), autocorrelations exp[-(t/T)^0.7]
// whose 0.1-crossing τ is quadratic in 1/v_flow, spatial correlations
// exp[-(y/λ)^0.55] with λ = 9 (A − 2.2)^-1.3, and hopper-shaped mean fields.
#include <cmath>
#include <vector>

#include "analysis/results.h"

namespace hopperflow::figtest {

inline analysis::RunAnalysis synthetic_run(double opening, double A0 = 2.2) {
  using namespace analysis;
  RunAnalysis r;
  r.path = "synthetic_A" + std::to_string(opening) + ".h5";
  r.scene_name = "synthetic";
  r.opening = opening;
  r.tau = 0.05;
  r.frames = 10000;
  double v = 0.33 * (opening - A0);
  r.v_flow = {v, 0.01, {}};
  r.region.ix0 = 1, r.region.ix1 = 8, r.region.iy0 = 17, r.region.iy1 = 34;

  FieldGrid g = FieldGrid::make(2.0, 20.0, 76.5);
  auto& f = r.fields;
  f.grid = g;
  f.frames = 10000;
  for (auto* a : {&f.count, &f.vx, &f.vy, &f.sxx, &f.sxy, &f.syx, &f.syy, &f.phi, &f.ncoll}) a->assign(g.size(), 0.0);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      std::size_t i = g.index(ix, iy);
      double x = g.x_center(ix), y = g.y_center(iy);
      double wall = 1 - 0.35 * std::exp(-std::min(x, 20 - x) / 1.5);  // slower shear layer at the walls
      double accel = y > 68 ? 1 + 1.5 * (y - 68) / 8 : 1.0;            // free fall near the top
      double outlet = y < 12 ? 1 + 0.8 * (12 - y) / 12 * std::exp(-std::pow((x - 10) / 4, 2)) : 1.0;
      f.count[i] = iy == g.ny - 1 ? 0.0 : 3.0;                          // empty top row
      f.vy[i] = -v * wall * accel * outlet;
      f.vx[i] = (y > 66 ? -0.25 * (x - 10) / 10 * (y - 66) / 10 : 0.01 * std::sin(ix * 1.7 + iy));
      double p = y < 72 ? 40 * (72 - y) / 72 : 0.0;
      f.syy[i] = p;
      f.sxx[i] = 0.8 * p;
      f.sxy[i] = f.syx[i] = 6 * (x - 10) / 10 * p / 40;
      f.phi[i] = y < 70 ? 0.8 : 0.3;
    }

  // Autocorrelations: τ_0.1 = a + b/v + c/v² per quantity.
  const double a[5] = {0.05, 0.08, 0.06, 0.1, 0.07}, b[5] = {0.05, 0.12, 0.08, 0.1, 0.09},
               c[5] = {0.01, 0.02, 0.03, 0.35, 0.04};
  double x = 1 / v;
  for (int q = 0; q < 5; ++q) {
    Autocorrelation ac;
    ac.quantity = kQuantities[q];
    double tau01 = a[q] + b[q] * x + c[q] * x * x;
    double T = tau01 / std::pow(std::log(10.0), 1 / 0.7);
    for (int k = 0; k <= 200; ++k) {
      double t = 0.05 * k;
      ac.lag.push_back(t);
      ac.C.push_back(std::exp(-std::pow(t / T, 0.7)));
      ac.C_err.push_back(0.01);
    }
    ac.tau_01 = {tau01, 0.02 * tau01, {}};
    r.autocorrelation.push_back(ac);
  }
  // Spatial correlations along y: stretched exponentials for v_y, σ_yy; fast decay otherwise.
  for (int q = 0; q < 5; ++q) {
    SpatialCorrelation sc;
    sc.quantity = kQuantities[q];
    sc.axis = Axis::y;
    bool long_ranged = sc.quantity == Quantity::vy || sc.quantity == Quantity::syy;
    double lambda = long_ranged ? (sc.quantity == Quantity::vy ? 9.0 : 6.0) * std::pow(opening - A0, -1.3) : 0.6;
    for (int k = 0; k <= 17; ++k) {
      double s = 2.0 * k;
      sc.separation.push_back(s);
      double wiggle = k == 0 ? 0.0 : 0.015 * std::sin(3.1 * k + opening);
      sc.C.push_back(std::exp(-std::pow(s / lambda, 0.55)) + wiggle);
      sc.C_err.push_back(k == 0 ? 0.0 : 0.02);
    }
    sc.fixed_beta.beta_fixed = true;
    sc.fixed_beta.lambda = {lambda, 0.05 * lambda, {}};
    sc.fixed_beta.beta = {0.55, 0.0, {}};
    sc.fixed_beta.converged = true;
    sc.fixed_beta.points = 17;
    sc.free_beta = sc.fixed_beta;
    sc.y_1e = {lambda, 0.05 * lambda, {}};
    sc.lambda_04 = {lambda * std::pow(std::log(2.5), 1 / 0.55), 0.1, {}};
    r.spatial.push_back(sc);
  }
  // Momentum balance: the shear gradient dominates fast flow, the pressure gradient slow flow.
  double share = std::clamp((v - 0.5) / 1.5, 0.1, 0.9);
  r.momentum.weight_density = {0.85, 0.01, {}};
  r.momentum.dx_sxy = {-0.8 * share, 0.02, {}};
  r.momentum.dy_syy = {-0.8 * (1 - share), 0.02, {}};
  return r;
}

inline analysis::SweepAnalysis synthetic_sweep(const std::vector<double>& openings) {
  using namespace analysis;
  SweepAnalysis s;
  const double A0 = 2.2;
  for (double A : openings) s.runs.push_back(synthetic_run(A, A0));
  std::vector<double> lx, ly_vy, ly_syy, ly_tau;
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    const auto& r = s.runs[i];
    EnsemblePoint e;
    e.opening = r.opening;
    e.members = {i};
    e.v_flow = r.v_flow;
    e.inv_v_flow = {1 / r.v_flow.value, 0.01, {}};
    for (int q = 0; q < 5; ++q) {
      e.tau_01[q] = r.autocorrelation[q].tau_01;
      e.lambda_y[q] = r.spatial[q].fixed_beta.lambda;
      e.lambda_04_y[q] = r.spatial[q].lambda_04;
    }
    e.y_s = r.spatial[1].y_1e;
    e.dx_sxy = r.momentum.dx_sxy;
    e.dy_syy = r.momentum.dy_syy;
    e.weight_density = r.momentum.weight_density;
    s.ensembles.push_back(e);
    lx.push_back(std::log(r.opening - A0));
    ly_vy.push_back(std::log(e.lambda_y[1].value));
    ly_syy.push_back(std::log(e.lambda_y[4].value));
    ly_tau.push_back(std::log(e.tau_01[3].value));
  }
  s.A0 = {A0, 0.1, {}};
  s.v_flow_linear = {{"c0", "c1"}, {-0.33 * A0, 0.33}, {0.01, 0.002}, true, "", 0.0, static_cast<int>(openings.size())};
  const double a[5] = {0.05, 0.08, 0.06, 0.1, 0.07}, b[5] = {0.05, 0.12, 0.08, 0.1, 0.09},
               c[5] = {0.01, 0.02, 0.03, 0.35, 0.04};
  for (int q = 0; q < 5; ++q)
    s.tau_vs_inv_v.push_back({kQuantities[q], {{"a", "b", "c"}, {a[q], b[q], c[q]}, {0.01, 0.01, 0.01}, true, "", 0.0, 5}});
  // Power laws by least squares in log–log (closed form).
  auto line_fit = [&](const std::vector<double>& y) {
    double n = static_cast<double>(lx.size()), sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < lx.size(); ++i) sx += lx[i], sy += y[i], sxx += lx[i] * lx[i], sxy += lx[i] * y[i];
    double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    double icpt = (sy - slope * sx) / n;
    return Fit{{"prefactor", "exponent"}, {std::exp(icpt), slope}, {0.1, 0.05}, true, "", 0.0, static_cast<int>(n)};
  };
  if (openings.size() >= 2) {
    s.power_laws.push_back({"lambda_vy", line_fit(ly_vy)});
    s.power_laws.push_back({"lambda_syy", line_fit(ly_syy)});
    s.power_laws.push_back({"tau_sxy", line_fit(ly_tau)});
  }
  return s;
}

}  // namespace hopperflow::figtest
