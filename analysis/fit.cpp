#include "analysis/fit.h"

#include <fmt/core.h>

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/NonLinearOptimization>

namespace hopperflow::analysis {
namespace {

Fit failed_fit(std::vector<std::string> names, std::string message, int points) {
  Fit f;
  f.params.assign(names.size(), kNaN);
  f.errors.assign(names.size(), kNaN);
  f.names = std::move(names);
  f.message = std::move(message);
  f.points = points;
  return f;
}

std::vector<std::string> coefficient_names(int degree) {
  std::vector<std::string> names;
  for (int k = 0; k <= degree; ++k) names.push_back(fmt::format("c{}", k));
  return names;
}

}  // namespace

Fit fit_polynomial(std::span<const double> x, std::span<const double> y, std::span<const double> sigma, int degree) {
  const bool weighted = !sigma.empty();
  std::vector<int> use;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    bool ok = std::isfinite(x[i]) && std::isfinite(y[i]);
    if (weighted) ok = ok && i < sigma.size() && std::isfinite(sigma[i]) && sigma[i] > 0;
    if (ok) use.push_back(static_cast<int>(i));
  }
  const int n = static_cast<int>(use.size()), p = degree + 1;
  if (n < p)
    return failed_fit(coefficient_names(degree),
                      fmt::format("{} usable points, a degree-{} fit needs at least {}", n, degree, p), n);

  Eigen::MatrixXd A(n, p);
  Eigen::VectorXd b(n);
  for (int r = 0; r < n; ++r) {
    const int i = use[r];
    const double w = weighted ? 1.0 / sigma[i] : 1.0;
    double xk = 1.0;
    for (int k = 0; k < p; ++k, xk *= x[i]) A(r, k) = w * xk;
    b(r) = w * y[i];
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < p)
    return failed_fit(coefficient_names(degree), "degenerate abscissae (design matrix is rank deficient)", n);
  const Eigen::VectorXd c = qr.solve(b);
  const double chi2 = (A * c - b).squaredNorm();
  // Covariance (AᵀA)⁻¹; without given errors scale by the residual variance.
  Eigen::MatrixXd cov = (A.transpose() * A).inverse();
  if (!weighted) cov *= n > p ? chi2 / (n - p) : kNaN;

  Fit f;
  f.names = coefficient_names(degree);
  for (int k = 0; k < p; ++k) {
    f.params.push_back(c(k));
    f.errors.push_back(std::sqrt(cov(k, k)));
  }
  f.converged = true;
  f.message = n > p || weighted ? "ok" : "exact (no residual dof: errors unknown)";
  f.residual = chi2;
  f.points = n;
  return f;
}

Fit fit_power_law(std::span<const double> x, std::span<const double> y, std::span<const double> sigma) {
  std::vector<double> lx, ly, ls;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!(x[i] > 0 && y[i] > 0 && std::isfinite(x[i]) && std::isfinite(y[i]))) continue;
    if (!sigma.empty() && !(i < sigma.size() && sigma[i] > 0 && std::isfinite(sigma[i]))) continue;
    lx.push_back(std::log(x[i]));
    ly.push_back(std::log(y[i]));
    if (!sigma.empty()) ls.push_back(sigma[i] / y[i]);  // σ(log y) = σ_y / y
  }
  Fit line = fit_polynomial(lx, ly, ls, 1);
  Fit f;
  f.names = {"prefactor", "exponent"};
  f.converged = line.converged;
  f.message = line.message;
  f.residual = line.residual;
  f.points = line.points;
  if (!line.converged) {
    f.params = {kNaN, kNaN};
    f.errors = {kNaN, kNaN};
    return f;
  }
  const double pre = std::exp(line.params[0]);
  f.params = {pre, line.params[1]};
  f.errors = {pre * line.errors[0], line.errors[1]};
  return f;
}

namespace {

// Residuals r_i = exp[-(s_i/λ)^β] - C_i in parameters (log λ [, β]).
struct StretchedExpFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  std::span<const double> s, C;
  double beta_fixed;
  bool fixed;

  int inputs() const { return fixed ? 1 : 2; }
  int values() const { return static_cast<int>(s.size()); }
  double beta(const Eigen::VectorXd& p) const { return fixed ? beta_fixed : p(1); }

  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
    const double lambda = std::exp(p(0)), b = beta(p);
    for (int i = 0; i < values(); ++i) r(i) = std::exp(-std::pow(s[i] / lambda, b)) - C[i];
    return 0;
  }
  int df(const Eigen::VectorXd& p, Eigen::MatrixXd& J) const {
    const double lambda = std::exp(p(0)), b = beta(p);
    for (int i = 0; i < values(); ++i) {
      const double ratio = s[i] / lambda, u = std::pow(ratio, b), f = std::exp(-u);
      J(i, 0) = f * u * b;                                               // ∂f/∂log λ
      if (!fixed) J(i, 1) = ratio > 0 ? -f * u * std::log(ratio) : 0.0;  // ∂f/∂β
    }
    return 0;
  }
};

std::string_view lm_status(Eigen::LevenbergMarquardtSpace::Status st) {
  using namespace Eigen::LevenbergMarquardtSpace;
  switch (st) {
    case RelativeReductionTooSmall:
      return "converged (relative reduction)";
    case RelativeErrorTooSmall:
      return "converged (relative error)";
    case RelativeErrorAndReductionTooSmall:
      return "converged (relative error and reduction)";
    case ImproperInputParameters:
      return "improper input parameters";
    case CosinusTooSmall:
      return "gradient orthogonal to residuals";
    case TooManyFunctionEvaluation:
      return "too many function evaluations";
    case FtolTooSmall:
      return "ftol too small";
    case XtolTooSmall:
      return "xtol too small";
    case GtolTooSmall:
      return "gtol too small";
    default:
      return "solver stopped";
  }
}

}  // namespace

StretchedExpFit fit_stretched_exponential(std::span<const double> s, std::span<const double> C, double beta,
                                          bool fixed_beta, double lambda_guess) {
  StretchedExpFit out;
  out.beta_fixed = fixed_beta;
  std::vector<double> xs, ys;
  for (std::size_t i = 0; i < s.size() && i < C.size(); ++i)
    if (s[i] > 0 && std::isfinite(s[i]) && std::isfinite(C[i])) {
      xs.push_back(s[i]);
      ys.push_back(C[i]);
    }
  out.points = static_cast<int>(xs.size());
  const int nparam = fixed_beta ? 1 : 2;
  auto fail = [&](std::string msg) {
    out.converged = false;
    out.message = std::move(msg);
    out.lambda = {kNaN, kNaN, out.message};
    out.beta = fixed_beta ? Value{beta, 0.0, {}} : Value{kNaN, kNaN, out.message};
    return out;
  };
  if (out.points < nparam + 1) return fail(fmt::format("{} separations > 0, need at least {}", out.points, nparam + 1));
  if (!(lambda_guess > 0) || !std::isfinite(lambda_guess)) lambda_guess = xs.back();

  StretchedExpFunctor fn{xs, ys, beta, fixed_beta};
  Eigen::VectorXd p(nparam);
  p(0) = std::log(lambda_guess);
  if (!fixed_beta) p(1) = beta;
  Eigen::LevenbergMarquardt<StretchedExpFunctor> lm(fn);
  lm.parameters.maxfev = 2000;
  const auto status = lm.minimize(p);
  using namespace Eigen::LevenbergMarquardtSpace;
  const bool solver_ok = status == RelativeReductionTooSmall || status == RelativeErrorTooSmall ||
                         status == RelativeErrorAndReductionTooSmall;
  if (!solver_ok) return fail(fmt::format("not converged: {}", lm_status(status)));
  const double lambda = std::exp(p(0)), b = fixed_beta ? beta : p(1);
  if (!std::isfinite(lambda) || lambda > 1e3 * xs.back() || lambda < 1e-6)
    return fail(fmt::format("not converged: lambda ran away to {:.3g}", lambda));
  if (lambda < 0.1 * xs.front())
    return fail(fmt::format("not resolved: the correlation is gone by the first separation {:g} (lambda -> {:.2g})",
                            xs.front(), lambda));
  if (!fixed_beta && !(b > 0.01 && b < 20)) return fail(fmt::format("not converged: beta ran away to {:.3g}", b));

  Eigen::VectorXd r(out.points);
  fn(p, r);
  out.converged = true;
  out.message = std::string(lm_status(status));
  out.residual = r.squaredNorm();
  out.lambda = {lambda, kNaN, {}};
  out.beta = {b, fixed_beta ? 0.0 : kNaN, {}};
  return out;
}

}  // namespace hopperflow::analysis
