// Correlation functions on synthetic series with known answers.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "analysis/correlation.h"
#include "analysis/measure.h"
#include "analysis/region.h"
#include "core/error.h"
#include "tests/support/synthetic_fields.h"

namespace hopperflow::analysis {
namespace {

TEST(TimeBlocks, CoverAllFramesContiguously) {
  const auto b = time_blocks(1003, 10);
  ASSERT_EQ(b.size(), 10u);
  EXPECT_EQ(b.front().first, 0);
  EXPECT_EQ(b.back().second, 1003);
  for (std::size_t i = 1; i < b.size(); ++i) EXPECT_EQ(b[i].first, b[i - 1].second);
}

TEST(FirstCrossing, InterpolatesLinearly) {
  const std::vector<double> x{0, 1, 2, 3}, y{1, 0.5, 0.2, 0.0};
  EXPECT_DOUBLE_EQ(*first_crossing(x, y, 0.35), 1.5);
  EXPECT_DOUBLE_EQ(*first_crossing(x, y, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(*first_crossing(x, y, 1.5), 0.0);
  EXPECT_FALSE(first_crossing(x, y, -0.1).has_value());
  // Only the first crossing counts, even if the curve comes back up.
  const std::vector<double> y2{1, 0.05, 0.9, 0.0};
  EXPECT_NEAR(*first_crossing(x, y2, 0.1), 1 - 0.05 / 0.95, 1e-12);
}

TEST(LaggedSums, FftMatchesDirectSums) {
  const auto x = fluctuations(testdata::ar1_series(3001, 4, 0.8, 11));
  const auto blocks = time_blocks(x.rows(), 3);
  const auto fft = lagged_sums(x, blocks, 50, LagMethod::fft);
  const auto direct = lagged_sums(x, blocks, 50, LagMethod::direct);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    EXPECT_LT((fft[b].S - direct[b].S).cwiseAbs().maxCoeff(), 1e-9 * direct[b].S.cwiseAbs().maxCoeff());
    EXPECT_EQ(fft[b].n, direct[b].n);
  }
}

TEST(Autocorrelation, Ar1DecayTimeRecovered) {
  // C(k) = φ^k, so C drops to 0.1 at k* = ln 0.1 / ln φ frames.
  const double phi = 0.9, tau = 0.05;
  const auto x = fluctuations(testdata::ar1_series(20000, 16, phi, 5));
  const auto blocks = time_blocks(x.rows(), 10);
  const auto a = measure_autocorrelation(Quantity::vy, x, blocks, 60, tau, bootstrap_samples(10, 200, 3));
  ASSERT_EQ(a.C.size(), 61u);
  EXPECT_NEAR(a.C[0], 1.0, 1e-12);
  EXPECT_NEAR(a.C[1], phi, 0.01);
  ASSERT_TRUE(a.tau_01.available());
  ASSERT_TRUE(std::isfinite(a.tau_01.error));
  const double expected = tau * std::log(0.1) / std::log(phi);
  EXPECT_GT(a.tau_01.error, 0.0);
  EXPECT_LT(a.tau_01.error, 0.1 * expected);
  EXPECT_NEAR(a.tau_01.value, expected, 4 * a.tau_01.error);
  // Curve errors are bootstrap errors: the estimate is within 4σ of φ^k.
  for (int k = 1; k <= 40; k += 13) EXPECT_NEAR(a.C[k], std::pow(phi, k), 4 * a.C_err[k] + 1e-3) << k;
}

TEST(Autocorrelation, NotReachingThresholdIsReportedNotANumber) {
  const auto x = fluctuations(testdata::ar1_series(4000, 4, 0.999, 2));
  const auto a =
      measure_autocorrelation(Quantity::sxy, x, time_blocks(x.rows(), 4), 20, 0.05, bootstrap_samples(4, 20, 1));
  EXPECT_FALSE(a.tau_01.available());
  EXPECT_NE(a.tau_01.note.find("does not drop to 0.1"), std::string::npos) << a.tau_01.note;
}

TEST(Autocorrelation, ConstantBoxesAreSkipped) {
  Eigen::MatrixXd x = testdata::ar1_series(2000, 3, 0.5, 9);
  x.col(1).setConstant(4.0);  // an always-empty box has no fluctuations
  const auto C = autocorrelation(lagged_sums(fluctuations(x), time_blocks(2000, 2), 5), all_blocks(2));
  EXPECT_NEAR(C[0], 1.0, 1e-12);
  EXPECT_NEAR(C[1], 0.5, 0.05);
}

TEST(SpatialCorrelation, ExponentialAlongYRecovered) {
  // β = 1: C(s) = exp(-s/λ). Fields are independent in time, so the
  // bootstrap errors are honest.
  const int cols = 8, rows = 18;
  const double box = 2.0, lambda = 6.0;
  const auto x = fluctuations(testdata::stretched_field(4000, cols, rows, box, lambda, 1.0, 21));
  const auto blocks = time_blocks(x.rows(), 10);
  const auto gram = block_gram(x, blocks);
  const auto s = measure_spatial(Quantity::vy, Axis::y, gram, cols, rows, box, 1.0, bootstrap_samples(10, 100, 4));
  ASSERT_EQ(s.C.size(), static_cast<std::size_t>(rows));
  EXPECT_NEAR(s.C[0], 1.0, 1e-12);
  ASSERT_TRUE(s.fixed_beta.converged) << s.fixed_beta.message;
  EXPECT_NEAR(s.fixed_beta.lambda.value, lambda, 4 * s.fixed_beta.lambda.error);
  ASSERT_TRUE(s.free_beta.converged) << s.free_beta.message;
  EXPECT_NEAR(s.free_beta.beta.value, 1.0, 4 * s.free_beta.beta.error);
  EXPECT_NEAR(s.free_beta.lambda.value, lambda, 4 * s.free_beta.lambda.error);
  EXPECT_LT(s.free_beta.lambda.error, 0.1 * lambda);
  // 1/e length is λ itself; λ_0.4 = λ·ln 2.5.
  EXPECT_NEAR(s.y_1e.value, lambda, 4 * s.y_1e.error + 0.05);
  EXPECT_NEAR(s.lambda_04.value, lambda * std::log(2.5), 4 * s.lambda_04.error + 0.05);
  // Along x the columns are independent: C(s > 0) ≈ 0.
  const auto sx = measure_spatial(Quantity::vy, Axis::x, gram, cols, rows, box, 1.0, bootstrap_samples(10, 50, 4));
  ASSERT_EQ(sx.C.size(), static_cast<std::size_t>(cols));
  for (int k = 1; k < cols; ++k) EXPECT_NEAR(sx.C[k], 0.0, 0.02);
}

TEST(SpatialCorrelation, StretchedExponentialRecovered) {
  const int cols = 8, rows = 18;
  const double box = 2.0, lambda = 4.0, beta = 0.55;
  const auto x = fluctuations(testdata::stretched_field(4000, cols, rows, box, lambda, beta, 8));
  const auto gram = block_gram(x, time_blocks(x.rows(), 10));
  const auto s = measure_spatial(Quantity::syy, Axis::y, gram, cols, rows, box, 0.55, bootstrap_samples(10, 100, 6));
  ASSERT_TRUE(s.free_beta.converged) << s.free_beta.message;
  EXPECT_NEAR(s.free_beta.beta.value, beta, 4 * s.free_beta.beta.error);
  EXPECT_NEAR(s.free_beta.lambda.value, lambda, 4 * s.free_beta.lambda.error);
  ASSERT_TRUE(s.fixed_beta.converged);
  EXPECT_NEAR(s.fixed_beta.lambda.value, lambda, 4 * s.fixed_beta.lambda.error);
  EXPECT_DOUBLE_EQ(s.fixed_beta.beta.value, 0.55);
}

// An exactly solvable field: one column of three boxes (rows 0, 1, 2 from
// below) over four frames built from the orthogonal zero-mean series
// x = (1, -1, 1, -1) and y = (1, 1, -1, -1), Σx² = Σy² = 4, Σxy = 0:
// Δ0 = x, Δ1 = x/2 + y, Δ2 = 2y. Gram sums: G00 = 4, G11 = 5, G22 = 16,
// G01 = 2, G12 = 8, G02 = 0.
TEST(SpatialCorrelation, NormalisationsOnAnExactlySolvableField) {
  Eigen::MatrixXd f(4, 3);
  const double x[] = {1, -1, 1, -1}, y[] = {1, 1, -1, -1};
  for (int t = 0; t < 4; ++t) f.row(t) << x[t], 0.5 * x[t] + y[t], 2 * y[t];
  const auto gram = block_gram(f, time_blocks(4, 1));
  const auto all = all_blocks(1);
  // The paper's Eq. (space): each pair divided by Σ_t Δ² of its starting (lower) box.
  const auto paper = spatial_correlation(gram, all, 1, 3, Axis::y);
  ASSERT_EQ(paper.size(), 3u);
  EXPECT_DOUBLE_EQ(paper[0], 1.0);
  EXPECT_DOUBLE_EQ(paper[1], 0.5 * (2.0 / 4.0 + 8.0 / 5.0));
  EXPECT_DOUBLE_EQ(paper[2], 0.0);
  // Starting from the upper box of each pair instead.
  const auto down = spatial_correlation(gram, all, 1, 3, Axis::y, SpatialNorm::start_box_downward);
  EXPECT_DOUBLE_EQ(down[1], 0.5 * (2.0 / 5.0 + 8.0 / 16.0));
  // The symmetric alternative: geometric mean of both boxes' sums.
  const auto geo = spatial_correlation(gram, all, 1, 3, Axis::y, SpatialNorm::geometric);
  EXPECT_DOUBLE_EQ(geo[1], 0.5 * (2.0 / std::sqrt(20.0) + 8.0 / std::sqrt(80.0)));
  // Along x (one row of three boxes) the paper's start box is the left one.
  Eigen::MatrixXd row = f;
  const auto gx = block_gram(row, time_blocks(4, 1));
  const auto px = spatial_correlation(gx, all, 3, 1, Axis::x);
  EXPECT_DOUBLE_EQ(px[1], paper[1]);
  EXPECT_DOUBLE_EQ(spatial_correlation(gx, all, 3, 1, Axis::x, SpatialNorm::start_box_downward)[1], paper[1]);
}

TEST(SpatialCorrelation, PaperNormalisationIsTheDefaultOfMeasureSpatial) {
  Eigen::MatrixXd f(4, 2);
  const double x[] = {1, -1, 1, -1}, y[] = {1, 1, -1, -1};
  for (int t = 0; t < 4; ++t) f.row(t) << x[t], 3 * x[t] + y[t];  // G00 = 4, G11 = 40, G01 = 12
  const auto gram = block_gram(f, time_blocks(4, 1));
  const auto s = measure_spatial(Quantity::vy, Axis::y, gram, 1, 2, 2.0, 0.55, {});
  EXPECT_DOUBLE_EQ(s.C[1], 3.0);  // > 1: the start box fluctuates less than its partner
  const auto g = measure_spatial(Quantity::vy, Axis::y, gram, 1, 2, 2.0, 0.55, {}, SpatialNorm::geometric);
  EXPECT_DOUBLE_EQ(g.C[1], 12.0 / std::sqrt(160.0));
}

TEST(Region, PaperDefaultsOnPaperGrid) {
  const auto grid = FieldGrid::make(2.0, 20.0, 76.5);
  const Region r = make_region(grid, 35, 70, 2, "test");
  EXPECT_EQ(r.ix0, 1);
  EXPECT_EQ(r.ix1, 8);
  EXPECT_EQ(r.iy0, 17);  // centre y = 35
  EXPECT_EQ(r.iy1, 34);  // centre y = 69
  EXPECT_EQ(r.boxes(), 8 * 18);
  const Region no_margin = make_region(grid, 35, 70, 0, "test");
  EXPECT_EQ(no_margin.columns(), 10);
}

TEST(Region, BadBoundsNameTheContext) {
  const auto grid = FieldGrid::make(2.0, 20.0, 76.5);
  auto message = [&](double y0, double y1, double margin) {
    try {
      make_region(grid, y0, y1, margin, "runs/x.h5");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(70, 35, 2).find("runs/x.h5"), std::string::npos);
  EXPECT_NE(message(80, 90, 2).find("rows"), std::string::npos);     // above the box
  EXPECT_NE(message(35, 36.5, 2).find("rows"), std::string::npos);   // a single row
  EXPECT_NE(message(35, 70, 9).find("columns"), std::string::npos);  // walls eat everything
  EXPECT_NE(message(75, 77, 0).find("rows"), std::string::npos);     // the cut top row is not whole
}

}  // namespace
}  // namespace hopperflow::analysis
