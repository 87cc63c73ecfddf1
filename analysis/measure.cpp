// Correlation curves with their bootstrap errors, thresholds and fits.
#include "analysis/measure.h"

#include <fmt/core.h>

#include <cmath>

#include "analysis/fit.h"

namespace hopperflow::analysis {
namespace {

Value crossing_value(std::span<const double> x, std::span<const double> y, double level, std::string_view what) {
  if (auto c = first_crossing(x, y, level)) return {*c, kNaN, {}};
  return {kNaN, kNaN, fmt::format("does not drop to {:g} within the {} ({:g})", level, what, x.back())};
}

}  // namespace

Autocorrelation measure_autocorrelation(Quantity q, const Eigen::MatrixXd& fluct,
                                        const std::vector<std::pair<Eigen::Index, Eigen::Index>>& blocks, int max_lag,
                                        double tau, const std::vector<std::vector<int>>& samples) {
  Autocorrelation a;
  a.quantity = q;
  const auto sums = lagged_sums(fluct, blocks, max_lag, LagMethod::fft);
  a.C = autocorrelation(sums, all_blocks(static_cast<int>(blocks.size())));
  for (int k = 0; k <= max_lag; ++k) a.lag.push_back(k * tau);
  a.tau_01 = crossing_value(a.lag, a.C, 0.1, "largest lag, --max-lag");
  std::vector<std::vector<double>> reps(a.C.size());
  std::vector<double> tau_reps;
  for (const auto& s : samples) {
    const auto C = autocorrelation(sums, s);
    for (std::size_t k = 0; k < C.size(); ++k) reps[k].push_back(C[k]);
    auto t = first_crossing(a.lag, C, 0.1);
    tau_reps.push_back(t ? *t : kNaN);
  }
  for (const auto& r : reps) a.C_err.push_back(replicate_std(r));
  if (a.tau_01.available()) a.tau_01.error = replicate_std(tau_reps);
  return a;
}

namespace {

double initial_lambda(std::span<const double> s, std::span<const double> C) {
  auto c = first_crossing(s, C, std::exp(-1.0));
  return c && *c > 0 ? *c : s.back();
}

}  // namespace

SpatialCorrelation measure_spatial(Quantity q, Axis axis, const std::vector<Eigen::MatrixXd>& gram, int cols, int rows,
                                   double box, double beta, const std::vector<std::vector<int>>& samples,
                                   SpatialNorm norm) {
  SpatialCorrelation sc;
  sc.quantity = q;
  sc.axis = axis;
  sc.C = spatial_correlation(gram, all_blocks(static_cast<int>(gram.size())), cols, rows, axis, norm);
  for (std::size_t s = 0; s < sc.C.size(); ++s) sc.separation.push_back(s * box);
  const double guess = initial_lambda(sc.separation, sc.C);
  sc.fixed_beta = fit_stretched_exponential(sc.separation, sc.C, beta, true, guess);
  sc.free_beta = fit_stretched_exponential(sc.separation, sc.C, beta, false, guess);
  sc.lambda_04 = crossing_value(sc.separation, sc.C, 0.4, "region");
  sc.y_1e = crossing_value(sc.separation, sc.C, std::exp(-1.0), "region");

  std::vector<std::vector<double>> reps(sc.C.size());
  std::vector<double> lam_fixed, lam_free, beta_free, l04, l1e;
  for (const auto& smp : samples) {
    const auto C = spatial_correlation(gram, smp, cols, rows, axis, norm);
    for (std::size_t k = 0; k < C.size(); ++k) reps[k].push_back(C[k]);
    const double g = initial_lambda(sc.separation, C);
    const auto ff = fit_stretched_exponential(sc.separation, C, beta, true, g);
    const auto fr = fit_stretched_exponential(sc.separation, C, beta, false, g);
    lam_fixed.push_back(ff.lambda.value);
    lam_free.push_back(fr.lambda.value);
    beta_free.push_back(fr.beta.value);
    auto c4 = first_crossing(sc.separation, C, 0.4);
    auto ce = first_crossing(sc.separation, C, std::exp(-1.0));
    l04.push_back(c4 ? *c4 : kNaN);
    l1e.push_back(ce ? *ce : kNaN);
  }
  for (const auto& r : reps) sc.C_err.push_back(replicate_std(r));
  if (sc.fixed_beta.converged) sc.fixed_beta.lambda.error = replicate_std(lam_fixed);
  if (sc.free_beta.converged) {
    sc.free_beta.lambda.error = replicate_std(lam_free);
    sc.free_beta.beta.error = replicate_std(beta_free);
  }
  if (sc.lambda_04.available()) sc.lambda_04.error = replicate_std(l04);
  if (sc.y_1e.available()) sc.y_1e.error = replicate_std(l1e);
  return sc;
}

Value block_value(double full, const std::vector<double>& per_block) {
  double m = 0;
  for (double v : per_block) m += v;
  m /= per_block.size();
  double s2 = 0;
  for (double v : per_block) s2 += (v - m) * (v - m);
  const double n = static_cast<double>(per_block.size());
  return {full, n > 1 ? std::sqrt(s2 / (n - 1) / n) : kNaN, {}};
}

}  // namespace hopperflow::analysis
