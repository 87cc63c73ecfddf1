// Fits on exact data (exact recovery) and on data that cannot be fitted.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/fit.h"

namespace hopperflow::analysis {
namespace {

TEST(FitPolynomial, QuadraticExactRecovery) {
  std::vector<double> x, y;
  for (double v = 0.5; v < 3.0; v += 0.4) {
    x.push_back(v);
    y.push_back(0.3 - 1.2 * v + 0.7 * v * v);
  }
  const Fit f = fit_polynomial(x, y, {}, 2);
  ASSERT_TRUE(f.converged) << f.message;
  EXPECT_NEAR(f.params[0], 0.3, 1e-10);
  EXPECT_NEAR(f.params[1], -1.2, 1e-10);
  EXPECT_NEAR(f.params[2], 0.7, 1e-10);
  EXPECT_LT(f.residual, 1e-20);
  EXPECT_LT(f.errors[2], 1e-8);  // no scatter, no uncertainty
}

TEST(FitPolynomial, WeightedErrorsScaleWithSigma) {
  const std::vector<double> x{1, 2, 3, 4}, y{2, 4, 6, 8}, s1{0.1, 0.1, 0.1, 0.1}, s2{0.2, 0.2, 0.2, 0.2};
  const Fit a = fit_polynomial(x, y, s1, 1), b = fit_polynomial(x, y, s2, 1);
  ASSERT_TRUE(a.converged && b.converged);
  EXPECT_NEAR(a.params[1], 2.0, 1e-12);
  EXPECT_NEAR(b.errors[1] / a.errors[1], 2.0, 1e-9);
  // Analytic slope error of an unweighted-equal-σ line: σ / sqrt(Σ(x - x̄)²).
  EXPECT_NEAR(a.errors[1], 0.1 / std::sqrt(5.0), 1e-12);
}

TEST(FitPolynomial, TooFewPointsIsNotConverged) {
  const std::vector<double> x{1, 2}, y{1, 2};
  const Fit f = fit_polynomial(x, y, {}, 2);
  EXPECT_FALSE(f.converged);
  EXPECT_TRUE(std::isnan(f.params[0]));
  EXPECT_FALSE(f.param("c0").available());
  EXPECT_NE(f.message.find("at least 3"), std::string::npos) << f.message;
  const std::vector<double> same{2, 2, 2}, yy{1, 2, 3};
  EXPECT_FALSE(fit_polynomial(same, yy, {}, 1).converged);  // all x equal
}

TEST(FitPowerLaw, ExactRecovery) {
  std::vector<double> x, y, s;
  for (double v : {0.8, 1.3, 1.8, 2.3, 2.8, 3.8}) {
    x.push_back(v);
    y.push_back(3.5 * std::pow(v, -1.3));
    s.push_back(0.05 * y.back());
  }
  const Fit f = fit_power_law(x, y, s);
  ASSERT_TRUE(f.converged);
  EXPECT_NEAR(f.param("exponent").value, -1.3, 1e-10);
  EXPECT_NEAR(f.param("prefactor").value, 3.5, 1e-9);
  EXPECT_GT(f.param("exponent").error, 0.0);  // from the given 5% errors
  // Non-positive points are dropped, not fitted.
  x.push_back(-1.0);
  y.push_back(2.0);
  s.push_back(0.1);
  EXPECT_EQ(fit_power_law(x, y, s).points, 6);
}

TEST(FitStretchedExponential, ExactRecoveryFixedAndFree) {
  std::vector<double> s, C;
  for (int k = 0; k < 18; ++k) {
    s.push_back(2.0 * k);
    C.push_back(std::exp(-std::pow(s.back() / 7.0, 0.55)));
  }
  const auto fixed = fit_stretched_exponential(s, C, 0.55, true, 3.0);
  ASSERT_TRUE(fixed.converged) << fixed.message;
  EXPECT_NEAR(fixed.lambda.value, 7.0, 1e-6);
  EXPECT_EQ(fixed.points, 17);  // s = 0 carries no information
  const auto free = fit_stretched_exponential(s, C, 0.8, false, 20.0);
  ASSERT_TRUE(free.converged) << free.message;
  EXPECT_NEAR(free.lambda.value, 7.0, 1e-5);
  EXPECT_NEAR(free.beta.value, 0.55, 1e-6);
}

TEST(FitStretchedExponential, NoDecayIsNotConverged) {
  // A correlation that never decays has no finite λ: reported, not a number.
  std::vector<double> s, C;
  for (int k = 0; k < 10; ++k) {
    s.push_back(k);
    C.push_back(1.0);
  }
  const auto f = fit_stretched_exponential(s, C, 0.55, true, 5.0);
  EXPECT_FALSE(f.converged);
  EXPECT_FALSE(f.lambda.available());
  EXPECT_FALSE(f.message.empty());
  // Gone by the first separation: λ is not resolved by the data.
  std::vector<double> gone(10, 0.0);
  gone[0] = 1.0;
  const auto unresolved = fit_stretched_exponential(s, gone, 0.55, true, 5.0);
  EXPECT_FALSE(unresolved.converged);
  EXPECT_FALSE(unresolved.lambda.available()) << unresolved.lambda.value;
  const auto few = fit_stretched_exponential(std::vector<double>{0, 1}, std::vector<double>{1, 0.5}, 0.55, false, 1);
  EXPECT_FALSE(few.converged);
  EXPECT_NE(few.message.find("need at least 3"), std::string::npos) << few.message;
}

}  // namespace
}  // namespace hopperflow::analysis
