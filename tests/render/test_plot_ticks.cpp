// Nice ticks on linear and log axes, tick labels, axis mapping round trips,
// rich-text markup.
#include <gtest/gtest.h>

#include <cmath>

#include "render/plot/layout.h"
#include "render/plot/rich_text.h"
#include "render/plot/ticks.h"

using namespace hopperflow::render::plot;

namespace {

void expect_values(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12 * std::max(1.0, std::abs(want[i])));
}

bool contains(const std::vector<double>& v, double x) {
  for (double u : v)
    if (std::abs(u - x) <= 1e-9 * std::abs(x)) return true;
  return false;
}

}  // namespace

TEST(NiceStep, OneTwoFiveFamily) {
  EXPECT_DOUBLE_EQ(nice_step(0, 10, 5), 2.0);
  EXPECT_DOUBLE_EQ(nice_step(0, 1, 5), 0.2);
  EXPECT_DOUBLE_EQ(nice_step(0, 100, 4), 20.0);   // raw 25 -> 2e1
  EXPECT_DOUBLE_EQ(nice_step(0, 3.5, 5), 0.5);    // raw 0.7 -> 5e-1
  EXPECT_DOUBLE_EQ(nice_step(0, 0.009, 3), 0.002);  // raw 0.003 -> 2e-3
  EXPECT_DOUBLE_EQ(nice_step(-80, 80, 4), 50.0);  // raw 40 -> 5e1
}

TEST(NiceLimits, WidenToStepMultiples) {
  auto [a, b] = nice_limits(0.13, 9.7, 5);
  EXPECT_DOUBLE_EQ(a, 0.0);
  EXPECT_DOUBLE_EQ(b, 10.0);
  auto [c, d] = nice_limits(-0.07, 1.0, 5);
  EXPECT_NEAR(c, -0.2, 1e-12);
  EXPECT_NEAR(d, 1.0, 1e-12);
  auto [e, f] = nice_limits(3.0, 3.0, 5);  // degenerate: widened, still contains 3
  EXPECT_LT(e, 3.0);
  EXPECT_GT(f, 3.0);
  auto [g, h] = nice_log_limits(0.03, 47);
  EXPECT_DOUBLE_EQ(g, 0.01);
  EXPECT_DOUBLE_EQ(h, 100.0);
  auto [i, j] = nice_log_limits(1.8, 5.8);  // under 2.5 decades: 1-2-5 mantissas
  EXPECT_DOUBLE_EQ(i, 1.0);
  EXPECT_DOUBLE_EQ(j, 10.0);
  auto [k, l] = nice_log_limits(2.1, 4.5);
  EXPECT_DOUBLE_EQ(k, 2.0);
  EXPECT_DOUBLE_EQ(l, 5.0);
}

TEST(LinearTicks, UnitRange) {
  Ticks t = linear_ticks(0, 1, 5);
  expect_values(t.major, {0, 0.2, 0.4, 0.6, 0.8, 1.0});
  EXPECT_EQ(t.labels, (std::vector<std::string>{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"}));
  // A 2-step is split in four: minors every 0.05, none on a major.
  EXPECT_EQ(t.minor.size(), 5u * 3u);
  EXPECT_TRUE(contains(t.minor, 0.05));
  EXPECT_FALSE(contains(t.minor, 0.2));
  EXPECT_TRUE(t.multiplier.empty());
}

TEST(LinearTicks, NegativeValuesUseMinusSignAndNoNegativeZero) {
  Ticks t = linear_ticks(-0.35, 1.05, 5);
  expect_values(t.major, {-0.2, 0, 0.2, 0.4, 0.6, 0.8, 1.0});
  EXPECT_EQ(t.labels.front(), "\u22120.2");
  EXPECT_EQ(t.labels[1], "0.0");
  EXPECT_EQ(format_tick(-1e-17, 2), "0.00");
  EXPECT_EQ(format_tick(-3, 0), "\u22123");
}

TEST(LinearTicks, IntegerStepsHaveNoDecimals) {
  Ticks t = linear_ticks(0, 76.5, 4);
  expect_values(t.major, {0, 20, 40, 60});
  EXPECT_EQ(t.labels, (std::vector<std::string>{"0", "20", "40", "60"}));
}

TEST(LinearTicks, LargeAndSmallValuesFactorOutAPowerOfTen) {
  Ticks big = linear_ticks(0, 2e5, 4);
  expect_values(big.major, {0, 5e4, 1e5, 1.5e5, 2e5});
  EXPECT_EQ(big.multiplier, "×10^{5}");
  EXPECT_EQ(big.labels.back(), "2.0");
  Ticks small = linear_ticks(-0.004, 0.004, 4);
  EXPECT_EQ(small.multiplier, "×10^{\u22123}");
  EXPECT_EQ(small.labels.front(), "\u22124");
}

TEST(LogTicks, DecadesWithMinors) {
  Ticks t = log_ticks(0.01, 100, 6);
  expect_values(t.major, {0.01, 0.1, 1, 10, 100});
  EXPECT_EQ(t.labels.front(), "10^{\u22122}");
  EXPECT_EQ(t.labels[2], "10^{0}");
  EXPECT_EQ(t.minor.size(), 4u * 8u);
  EXPECT_TRUE(contains(t.minor, 0.02));
  EXPECT_TRUE(contains(t.minor, 50));
}

TEST(LogTicks, ManyDecadesThinOutMajors) {
  Ticks t = log_ticks(1e-3, 1e6, 5);  // 10 decades, at most 5 majors -> every 2nd
  expect_values(t.major, {1e-2, 1, 1e2, 1e4, 1e6});
  EXPECT_TRUE(contains(t.minor, 1e-3));
  EXPECT_TRUE(contains(t.minor, 1e5));
}

TEST(LogTicks, TwoDecadesGetOneTwoFiveLabelsUnlessTooMany) {
  Ticks t = log_ticks(0.05, 2, 8);
  expect_values(t.major, {0.05, 0.1, 0.2, 0.5, 1, 2});
  EXPECT_EQ(t.labels.front(), "0.05");
  Ticks few = log_ticks(0.05, 2, 4);  // six 1-2-5 labels are too many: decades only
  expect_values(few.major, {0.1, 1});
  EXPECT_EQ(few.labels.back(), "10^{0}");
  auto [a, b] = nice_log_limits(0.05, 1.5);
  EXPECT_DOUBLE_EQ(a, 0.05);
  EXPECT_DOUBLE_EQ(b, 2.0);
}

TEST(LogTicks, ShortRangesUseMantissas) {
  Ticks a = log_ticks(1.5, 12, 6);
  expect_values(a.major, {2, 5, 10});
  EXPECT_EQ(a.labels, (std::vector<std::string>{"2", "5", "10"}));
  expect_values(a.minor, {3, 4, 6, 7, 8, 9});
  Ticks b = log_ticks(2.0, 6.0, 6);  // only 2, 5 from 1-2-5: falls back to 1..9
  expect_values(b.major, {2, 3, 4, 5, 6});
  Ticks c = log_ticks(0.15, 0.6, 6);
  expect_values(c.major, {0.2, 0.3, 0.4, 0.5, 0.6});
  EXPECT_EQ(c.labels.front(), "0.2");
}

TEST(AxisMap, LinearRoundTrip) {
  AxisMap m{Scale::Linear, -2, 6, 100, 900};
  EXPECT_DOUBLE_EQ(m.to_px(-2), 100);
  EXPECT_DOUBLE_EQ(m.to_px(6), 900);
  EXPECT_DOUBLE_EQ(m.to_px(2), 500);
  for (double v : {-2.0, -0.3, 0.0, 1.7, 5.99}) EXPECT_NEAR(m.from_px(m.to_px(v)), v, 1e-12);
  AxisMap y{Scale::Linear, 0, 1, 800, 50};  // y axes run upward
  EXPECT_DOUBLE_EQ(y.to_px(0.2), 650);
  EXPECT_NEAR(y.from_px(y.to_px(0.77)), 0.77, 1e-12);
}

TEST(AxisMap, LogRoundTripAndGeometricMidpoint) {
  AxisMap m{Scale::Log, 0.01, 100, 0, 400};
  EXPECT_NEAR(m.to_px(1), 200, 1e-9);   // geometric midpoint at the centre
  EXPECT_NEAR(m.to_px(0.1), 100, 1e-9);
  for (double v : {0.01, 0.037, 1.0, 42.0, 100.0}) EXPECT_NEAR(m.from_px(m.to_px(v)) / v, 1.0, 1e-12);
  EXPECT_FALSE(m.in_range(0.0));
  EXPECT_FALSE(m.in_range(-1.0));
  EXPECT_FALSE(m.in_range(200.0));
  EXPECT_TRUE(m.in_range(100.0));
}

TEST(RichText, SubAndSuperscripts) {
  auto runs = parse_rich_text("σ_{yy}");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0], (TextRun{"σ", 0}));
  EXPECT_EQ(runs[1], (TextRun{"yy", -1}));
  auto r2 = parse_rich_text("⟨v_y(y)v_y(0)⟩");
  ASSERT_EQ(r2.size(), 5u);
  EXPECT_EQ(r2[1], (TextRun{"y", -1}));
  EXPECT_EQ(r2[2], (TextRun{"(y)v", 0}));
  auto r3 = parse_rich_text("10^{−2} a\\_b");
  ASSERT_EQ(r3.size(), 3u);
  EXPECT_EQ(r3[1], (TextRun{"−2", 1}));
  EXPECT_EQ(r3[2].text, " a_b");
  EXPECT_EQ(plain_text("A − A_0"), "A − A0");
  auto r4 = parse_rich_text("x_σ");  // a bare marker takes one whole UTF-8 code point
  ASSERT_EQ(r4.size(), 2u);
  EXPECT_EQ(r4[1].text, "σ");
  // A file name shown literally: escaped, it parses back to itself as one baseline run.
  auto r5 = parse_rich_text(escape_rich_text("A4.5_seed1^2"));
  ASSERT_EQ(r5.size(), 1u);
  EXPECT_EQ(r5[0], (TextRun{"A4.5_seed1^2", 0}));
}
