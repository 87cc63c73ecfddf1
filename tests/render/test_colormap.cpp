// Colormaps against the published 256-entry tables (matplotlib's
// _cm_listed.py): endpoints, the centre entry 128 and entries between the
// stored anchors (interpolation must stay within 1/255 + rounding).
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "render/colormap.h"

using namespace hopperflow;
using namespace hopperflow::render;

namespace {
void expect_entry(const Colormap& m, int index, Rgb want, double tol) {
  const Rgb got = m(index / 255.0);
  EXPECT_NEAR(got.r, want.r, tol) << m.name() << "[" << index << "]";
  EXPECT_NEAR(got.g, want.g, tol) << m.name() << "[" << index << "]";
  EXPECT_NEAR(got.b, want.b, tol) << m.name() << "[" << index << "]";
}
}  // namespace

TEST(Colormap, EndpointsAndMidpointsMatchPublishedTables) {
  const double exact = 1e-6, interp = 1.0 / 255;
  expect_entry(colormap("viridis"), 0, {0.267004f, 0.004874f, 0.329415f}, exact);
  expect_entry(colormap("viridis"), 128, {0.127568f, 0.566949f, 0.550556f}, exact);
  expect_entry(colormap("viridis"), 255, {0.993248f, 0.906157f, 0.143936f}, exact);
  expect_entry(colormap("viridis"), 100, {0.166617f, 0.463708f, 0.558119f}, interp);
  expect_entry(colormap("magma"), 0, {0.001462f, 0.000466f, 0.013866f}, exact);
  expect_entry(colormap("magma"), 128, {0.716387f, 0.214982f, 0.475290f}, exact);
  expect_entry(colormap("magma"), 255, {0.987053f, 0.991438f, 0.749504f}, exact);
  expect_entry(colormap("magma"), 219, {0.997341f, 0.733545f, 0.505167f}, interp);
  expect_entry(colormap("inferno"), 128, {0.735683f, 0.215906f, 0.330245f}, exact);
  expect_entry(colormap("inferno"), 255, {0.988362f, 0.998364f, 0.644924f}, exact);
  expect_entry(colormap("inferno"), 60, {0.316282f, 0.053490f, 0.425116f}, interp);
  expect_entry(colormap("plasma"), 0, {0.050383f, 0.029803f, 0.527975f}, exact);
  expect_entry(colormap("plasma"), 128, {0.798216f, 0.280197f, 0.469538f}, exact);
  expect_entry(colormap("plasma"), 255, {0.940015f, 0.975158f, 0.131326f}, exact);
  expect_entry(colormap("cividis"), 0, {0.0f, 0.135112f, 0.304751f}, exact);
  expect_entry(colormap("cividis"), 128, {0.488697f, 0.485318f, 0.471008f}, exact);
  expect_entry(colormap("cividis"), 255, {0.995737f, 0.909344f, 0.217772f}, exact);
  expect_entry(colormap("cividis"), 23, {0.003602f, 0.195911f, 0.441564f}, interp);
}

TEST(Colormap, ClampsAndMapsRanges) {
  const auto& v = colormap("viridis");
  const Rgb lo = v(-3), hi = v(7), nan = v(std::nan(""));
  EXPECT_FLOAT_EQ(lo.r, v(0).r);
  EXPECT_FLOAT_EQ(hi.g, v(1).g);
  EXPECT_FLOAT_EQ(nan.b, v(0).b);
  const Rgba8 px = v.rgba8(15, 10, 20);  // centre of the range
  EXPECT_NEAR(px[0], 0.5 * (0.127568 + 0.128729) * 255, 1.0);
  EXPECT_EQ(px[3], 255);
}

namespace {
double luminance(Rgb c) {
  auto lin = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
  return 0.2126 * lin(c.r) + 0.7152 * lin(c.g) + 0.0722 * lin(c.b);
}
}  // namespace

TEST(Colormap, CoolWarmIsNeutralAtZeroAndSymmetricInLightness) {
  const auto& d = colormap("coolwarm");
  EXPECT_TRUE(d.diverging());
  EXPECT_FALSE(colormap("viridis").diverging());
  const Rgb mid = d(0.5);  // Moreland's white point: M = 88, i.e. (221, 221, 221)
  EXPECT_NEAR(mid.r * 255, 221, 1.5);
  EXPECT_NEAR(mid.g * 255, 221, 1.5);
  EXPECT_NEAR(mid.b * 255, 221, 1.5);
  // Published endpoints (59, 76, 192) and (180, 4, 38).
  EXPECT_NEAR(d(0).r * 255, 59, 0.6);
  EXPECT_NEAR(d(0).b * 255, 192, 0.6);
  EXPECT_NEAR(d(1).r * 255, 180, 0.6);
  EXPECT_NEAR(d(1).g * 255, 4, 0.6);
  // Lightness falls off monotonically and about equally on both sides.
  double prev = luminance(mid);
  for (double t : {0.4, 0.25, 0.1, 0.0}) {
    const double lo = luminance(d(t)), hi = luminance(d(1 - t));
    EXPECT_LT(lo, prev + 1e-9) << t;
    prev = lo;
    EXPECT_NEAR(lo / hi, 1.0, 0.35) << t;
  }
}

TEST(Colormap, RdBuIsWhiteAtZeroBlueBelowRedAbove) {
  const auto& d = colormap("rdbu");
  EXPECT_TRUE(d.diverging());
  EXPECT_GT(d(0.5).r, 0.95f);
  EXPECT_GT(d(0.5).b, 0.95f);
  EXPECT_GT(d(0.0).b, d(0.0).r);
  EXPECT_GT(d(1.0).r, d(1.0).b);
}

TEST(Colormap, UnknownNameIsAClearError) {
  EXPECT_NO_THROW(colormap("Viridis"));
  try {
    colormap("viridus");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("viridus"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("viridis"), std::string::npos);
  }
}
