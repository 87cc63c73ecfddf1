#pragma once
// Least-squares fits used by the analysis: weighted polynomials (linear,
// quadratic), power laws in log–log, and the stretched exponential
// exp[-(s/λ)^β] by Levenberg–Marquardt (Eigen). Every function returns a Fit
// with converged = false and a message instead of throwing on bad data.
#include <span>
#include <vector>

#include "analysis/results.h"

namespace hopperflow::analysis {

// Weighted least squares y = Σ_k c_k x^k, k = 0..degree. `sigma` (optional,
// same length as y, all > 0) are absolute one-sigma errors of y; without
// them the parameter errors come from the residual scatter (needs more
// points than parameters). Params are named c0, c1, ...
//
//   auto f = fit_polynomial(x, y, {}, 1);  // f.params = {intercept, slope}
Fit fit_polynomial(std::span<const double> x, std::span<const double> y, std::span<const double> sigma, int degree);

// Power law y = prefactor · x^exponent fitted as a line in (log x, log y),
// weighted by sigma/y when sigma is given. Points with x <= 0 or y <= 0 or
// non-finite values are dropped. Params {"prefactor", "exponent"}.
//
//   auto f = fit_power_law(a_minus_a0, lambda, lambda_err);
Fit fit_power_law(std::span<const double> x, std::span<const double> y, std::span<const double> sigma);

// Stretched exponential C(s) = exp[-(s/λ)^β] by Levenberg–Marquardt on the
// unweighted residuals, λ (and β unless `fixed_beta`) free, starting from
// λ = lambda_guess. Not converged when the solver does not report
// convergence, λ runs away (> 1e3 · max s), λ is unresolved (< 0.1 · the
// smallest s > 0: the correlation is gone by the first point) or β leaves
// (0.01, 20).
//
//   auto f = fit_stretched_exponential(sep, C, 0.55, true, 5.0);
StretchedExpFit fit_stretched_exponential(std::span<const double> s, std::span<const double> C, double beta,
                                          bool fixed_beta, double lambda_guess);

}  // namespace hopperflow::analysis
