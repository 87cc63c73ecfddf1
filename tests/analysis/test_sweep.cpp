// Sweep fits on exact synthetic per-run results: A0, power laws, quadratics,
// ensembles over seeds.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/results.h"

namespace hopperflow::analysis {
namespace {

constexpr double kA0 = 2.2;

// One run at opening A with exact laws; `shift` is added to v_flow so two
// seeds of one opening average to the exact value.
RunAnalysis fake_run(double A, std::uint64_t seed, double shift) {
  RunAnalysis r;
  r.path = "A" + std::to_string(A) + "_s" + std::to_string(seed) + ".h5";
  r.scene_name = "paper";
  r.tau = 0.05;
  r.opening = A;
  r.seed = seed;
  const double v = 0.25 * (A - kA0);
  r.v_flow = {v + shift, 0.01, {}};
  r.flux = {10 * v, 0.1, {}};
  const double x = 1 / v;
  r.momentum.dx_sxy = {-(0.1 + 0.05 * A), 0.01, {}};
  r.momentum.dy_syy = {-(0.8 - 0.05 * A), 0.01, {}};
  for (Quantity q : kQuantities) {
    Autocorrelation a;
    a.quantity = q;
    const double tau = q == Quantity::sxy ? 0.8 * std::pow(A - kA0, -1.6) : 0.1 + 0.2 * x + 0.3 * x * x;
    a.tau_01 = {tau, 0.01 * tau, {}};
    r.autocorrelation.push_back(a);
    for (Axis axis : {Axis::y, Axis::x}) {
      SpatialCorrelation s;
      s.quantity = q;
      s.axis = axis;
      const double lambda = q == Quantity::syy ? 3.0 * std::pow(A - kA0, -1.4) : 5.0 * std::pow(A - kA0, -1.3);
      s.fixed_beta.converged = true;
      s.fixed_beta.lambda = {lambda, 0.02 * lambda, {}};
      s.free_beta.converged = true;
      s.free_beta.lambda = {2 * lambda, 0.04 * lambda, {}};
      s.free_beta.beta = {0.6, 0.01, {}};
      s.lambda_04 = {0.5 * lambda, 0.01 * lambda, {}};
      s.y_1e = {2 * lambda, 0.1, {}};
      r.spatial.push_back(s);
    }
  }
  return r;
}

std::vector<RunAnalysis> sweep_runs() {
  std::vector<RunAnalysis> runs;
  for (double A : {6.0, 3.0, 5.0, 4.0, 3.5})  // out of order on purpose
    for (std::uint64_t seed : {1u, 2u}) runs.push_back(fake_run(A, seed, seed == 1 ? 0.002 : -0.002));
  return runs;
}

TEST(Sweep, EnsemblesAverageSeeds) {
  const auto sw = analyze_sweep(sweep_runs());
  ASSERT_EQ(sw.runs.size(), 10u);
  ASSERT_EQ(sw.ensembles.size(), 5u);
  EXPECT_DOUBLE_EQ(sw.ensembles.front().opening, 3.0);
  EXPECT_DOUBLE_EQ(sw.ensembles.back().opening, 6.0);
  for (std::size_t i = 1; i < sw.runs.size(); ++i) EXPECT_LE(sw.runs[i - 1].opening, sw.runs[i].opening);
  const auto& e = sw.ensembles[1];  // A = 3.5
  ASSERT_EQ(e.members.size(), 2u);
  EXPECT_NEAR(e.v_flow.value, 0.25 * (3.5 - kA0), 1e-12);
  // The seeds differ by ±0.002 (standard error 0.002), less than their own
  // errors of 0.01 imply for the mean: the error is the propagated one.
  EXPECT_NEAR(e.v_flow.error, 0.01 / std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(sw.warnings.empty());
}

// Seeds that scatter more than their own errors say: the spread sets the error.
TEST(Sweep, EnsembleErrorIsTheSpreadWhenSeedsDisagree) {
  std::vector<RunAnalysis> runs;
  for (std::uint64_t seed : {1u, 2u, 3u}) runs.push_back(fake_run(5.0, seed, 0.03 * (static_cast<double>(seed) - 2.0)));
  const auto sw = analyze_sweep(runs);
  ASSERT_EQ(sw.ensembles.size(), 1u);
  const auto& e = sw.ensembles[0];
  EXPECT_NEAR(e.v_flow.value, 0.25 * (5.0 - kA0), 1e-12);
  EXPECT_NEAR(e.v_flow.error, 0.03 / std::sqrt(3.0), 1e-12);  // sd 0.03 over 3 seeds; own errors give 0.0058
}

TEST(Sweep, LinearFlowFitGivesA0) {
  const auto sw = analyze_sweep(sweep_runs());
  ASSERT_TRUE(sw.v_flow_linear.converged) << sw.v_flow_linear.message;
  EXPECT_NEAR(sw.v_flow_linear.params[1], 0.25, 1e-10);
  ASSERT_TRUE(sw.A0.available());
  EXPECT_NEAR(sw.A0.value, kA0, 1e-10);
  EXPECT_GT(sw.A0.error, 0.0);
  EXPECT_LT(sw.A0.error, 0.1);
}

TEST(Sweep, PowerLawExponentsRecovered) {
  const auto sw = analyze_sweep(sweep_runs());
  ASSERT_EQ(sw.power_laws.size(), 3u);
  const double expected[] = {-1.3, -1.4, -1.6};
  const char* names[] = {"lambda_vy", "lambda_syy", "tau_sxy"};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(sw.power_laws[i].quantity, names[i]);
    const Value p = sw.power_laws[i].fit.param("exponent");
    ASSERT_TRUE(p.available()) << sw.power_laws[i].fit.message;
    EXPECT_NEAR(p.value, expected[i], 1e-8);
    EXPECT_GT(p.error, 0.0);
  }
}

// Every length method, A0 fitted and fixed, all openings and the paper's
// window: the exact laws come back in each, side by side.
TEST(Sweep, PowerLawVariantsSideBySide) {
  AnalysisOptions o;
  o.window_v_min = 0.4;  // v_flow = 0.25 (A - 2.2): A = 4, 5, 6 have 0.45, 0.7, 0.95
  o.window_count = 3;
  o.fixed_a0 = kA0;
  const auto sw = analyze_sweep(sweep_runs(), o);
  EXPECT_EQ(sw.window_openings, (std::vector<double>{4, 5, 6}));
  ASSERT_TRUE(sw.A0_window.available()) << sw.A0_window.note;
  EXPECT_NEAR(sw.A0_window.value, kA0, 1e-9);
  ASSERT_EQ(sw.power_law_variants.size(), 28u);
  int seen = 0;
  for (const auto& v : sw.power_law_variants) {
    const Value p = v.fit.param("exponent");
    ASSERT_TRUE(p.available()) << v.quantity << " " << v.method << " " << v.a0_mode << " " << v.window << ": "
                               << v.fit.message;
    const double expected = v.quantity == "tau_sxy" ? -1.6 : v.quantity == "lambda_syy" ? -1.4 : -1.3;
    EXPECT_NEAR(p.value, expected, 1e-7) << v.quantity << " " << v.method;
    EXPECT_EQ(v.openings.size(), v.window == "paper" ? 3u : 5u);
    if (v.a0_mode == "fixed") {
      EXPECT_DOUBLE_EQ(v.a0.value, kA0);
    }
    if (v.method == "fit_free_beta" && v.quantity == "lambda_vy" && v.window == "all" && v.a0_mode == "fitted") {
      EXPECT_NEAR(v.fit.param("prefactor").value, 10.0, 1e-6);  // 2 λ
      ++seen;
    }
  }
  EXPECT_EQ(seen, 1);
  // β of the two-parameter fit is averaged per opening.
  EXPECT_NEAR(sw.ensembles[0].beta_free_y[static_cast<int>(Quantity::vy)].value, 0.6, 1e-12);
  // A fixed A0 below the true one stretches A - A0: a steeper apparent law.
  o.fixed_a0 = 1.5;
  const auto off = analyze_sweep(sweep_runs(), o);
  for (const auto& v : off.power_law_variants) {
    if (v.a0_mode == "fixed" && v.quantity == "tau_sxy") {
      EXPECT_LT(v.fit.param("exponent").value, -1.7);
    }
  }
}

TEST(Sweep, GradientCrossoverFound) {
  // -dx_sxy = 0.1 + 0.05 A and -dy_syy = 0.8 - 0.05 A are equal at A = 7, beyond the openings 3..6.
  const auto sw = analyze_sweep(sweep_runs());
  ASSERT_TRUE(sw.crossover_A.available()) << sw.crossover_A.note;
  EXPECT_NEAR(sw.crossover_A.value, 7.0, 1e-9);
  EXPECT_GT(sw.crossover_A.error, 0.0);
  EXPECT_NE(sw.crossover_A.note.find("extrapolated"), std::string::npos);
}

TEST(Sweep, QuadraticTauFitsExact) {
  const auto sw = analyze_sweep(sweep_runs());
  ASSERT_EQ(sw.tau_vs_inv_v.size(), 5u);
  const Fit& f = sw.tau_vs_inv_v[0].fit;  // vx
  ASSERT_TRUE(f.converged) << f.message;
  EXPECT_NEAR(f.param("a").value, 0.1, 1e-8);
  EXPECT_NEAR(f.param("b").value, 0.2, 1e-8);
  EXPECT_NEAR(f.param("c").value, 0.3, 1e-8);
}

TEST(Sweep, SingleRunReportsFitsAsNotConverged) {
  const auto sw = analyze_sweep({fake_run(4.0, 1, 0.0)});
  EXPECT_EQ(sw.ensembles.size(), 1u);
  EXPECT_FALSE(sw.v_flow_linear.converged);
  EXPECT_FALSE(sw.A0.available());
  EXPECT_FALSE(sw.A0.note.empty());
  for (const auto& p : sw.power_laws) EXPECT_FALSE(p.fit.param("exponent").available());
}

TEST(Sweep, DuplicateSeedIsWarned) {
  const auto sw = analyze_sweep({fake_run(4.0, 1, 0.0), fake_run(4.0, 1, 0.0), fake_run(5.0, 1, 0.0)});
  ASSERT_EQ(sw.warnings.size(), 1u);
  EXPECT_NE(sw.warnings[0].find("seed 1"), std::string::npos) << sw.warnings[0];
}

TEST(Sweep, MixedBasesInOneEnsembleAreWarned) {
  RunAnalysis funnel = fake_run(4.0, 2, 0.0);
  funnel.funnel_angle = 45;  // a funnel run among flat-base ones: not the same system
  const auto sw = analyze_sweep({fake_run(4.0, 1, 0.0), funnel, fake_run(5.0, 1, 0.0)});
  ASSERT_EQ(sw.warnings.size(), 1u);
  EXPECT_NE(sw.warnings[0].find("funnel angle"), std::string::npos) << sw.warnings[0];
}

// A clogged run (a jammed pile with a flow speed far off the law) must not
// move its ensemble or the fits: it is left out, with a warning naming it.
TEST(Sweep, CloggedRunsAreLeftOutOfTheirEnsemble) {
  auto runs = sweep_runs();
  RunAnalysis jammed = fake_run(4.0, 3, 0.0);
  jammed.v_flow = {0.01, 0.001, {}};
  jammed.t_end = 100;
  jammed.clogged_at = 60;
  runs.push_back(jammed);
  const auto sw = analyze_sweep(runs);
  const auto& e = sw.ensembles[2];  // A = 4
  ASSERT_DOUBLE_EQ(e.opening, 4.0);
  EXPECT_EQ(e.members.size(), 2u);
  ASSERT_EQ(e.clogged.size(), 1u);
  EXPECT_EQ(sw.runs[e.clogged[0]].seed, 3u);
  EXPECT_NEAR(e.v_flow.value, 0.25 * (4.0 - kA0), 1e-12);  // the two flowing seeds only
  EXPECT_NEAR(sw.A0.value, kA0, 1e-10);
  ASSERT_EQ(sw.warnings.size(), 1u);
  EXPECT_NE(sw.warnings[0].find("clogged at t = 60"), std::string::npos) << sw.warnings[0];
  EXPECT_NE(sw.warnings[0].find(jammed.path), std::string::npos) << sw.warnings[0];

  // Kept on request: then it does move the mean.
  const auto kept = analyze_sweep(runs, true);
  EXPECT_EQ(kept.ensembles[2].members.size(), 3u);
  EXPECT_TRUE(kept.ensembles[2].clogged.empty());
  EXPECT_LT(kept.ensembles[2].v_flow.value, 0.25 * (4.0 - kA0) - 0.1);
}

TEST(Sweep, AnOpeningWhereEveryRunClogged) {
  auto runs = sweep_runs();
  for (auto& r : runs)
    if (r.opening == 3.0) r.clogged_at = 10;
  const auto sw = analyze_sweep(runs);
  const auto& e = sw.ensembles[0];
  ASSERT_DOUBLE_EQ(e.opening, 3.0);
  EXPECT_TRUE(e.members.empty());
  EXPECT_EQ(e.clogged.size(), 2u);
  EXPECT_FALSE(e.v_flow.available());
  EXPECT_NE(e.v_flow.note.find("clogged"), std::string::npos) << e.v_flow.note;
  // The fits use the four flowing openings and still find the exact laws.
  ASSERT_TRUE(sw.A0.available());
  EXPECT_NEAR(sw.A0.value, kA0, 1e-10);
  EXPECT_EQ(sw.v_flow_linear.points, 4);
}

}  // namespace
}  // namespace hopperflow::analysis
