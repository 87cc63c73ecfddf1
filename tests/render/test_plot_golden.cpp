// Golden images, one per figure type (line plot with error bars and legend,
// log–log plot with fits, contour maps with colorbars), rendered from
// analytic data and compared with a tolerance. Regenerate after an intended
// change with HOPPER_UPDATE_GOLDEN=1 (and look at the new PNGs).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "render/image.h"
#include "render/plot/figure.h"
#include "render/plot/plot_render.h"

namespace fs = std::filesystem;
using namespace hopperflow::render;
using namespace hopperflow::render::plot;

namespace {

const fs::path kGoldenDir = fs::path(HOPPER_GOLDEN_DIR);

// Small images keep the goldens small; everything scales with the font.
RenderOptions small_options() {
  RenderOptions o;
  o.width = 480;
  o.font_px = 13;
  o.line_px = 1.8;
  o.marker_px = 8;
  o.map_panel_width = 260;
  return o;
}

struct Difference {
  double mean_abs = 0;      // mean |Δ| over all channels, in 0..255
  double frac_differ = 0;   // fraction of pixels with some channel off by more than 48
};

Difference compare(const Image& a, const Image& b) {
  Difference d;
  std::size_t n = static_cast<std::size_t>(a.width) * a.height, differ = 0;
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    int worst = 0;
    for (int c = 0; c < 4; ++c) {
      int delta = std::abs(int(a.pixels[4 * i + c]) - int(b.pixels[4 * i + c]));
      sum += delta;
      worst = std::max(worst, delta);
    }
    differ += worst > 48;
  }
  d.mean_abs = sum / (4.0 * n);
  d.frac_differ = static_cast<double>(differ) / n;
  return d;
}

void check_golden(const Figure& fig, const std::string& name) {
  Image img = render_figure(fig, small_options());
  fs::path golden = kGoldenDir / (name + ".png");
  if (const char* up = std::getenv("HOPPER_UPDATE_GOLDEN"); up && std::string(up) == "1") {
    fs::create_directories(kGoldenDir);
    write_png(golden, img, {{"golden", name}}, 9);
    GTEST_SKIP() << "golden image updated: " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing; run with HOPPER_UPDATE_GOLDEN=1";
  Image ref = read_png(golden).image;
  ASSERT_EQ(img.width, ref.width) << name;
  ASSERT_EQ(img.height, ref.height) << name;
  Difference d = compare(img, ref);
  EXPECT_LT(d.mean_abs, 1.5) << name;
  EXPECT_LT(d.frac_differ, 0.005) << name;
  if (d.mean_abs >= 1.5 || d.frac_differ >= 0.005) write_png(fs::temp_directory_path() / (name + "_actual.png"), img);
}

// Series k of a figure: markers at `xs`, y = f(x) + noise(i) with error bars yerr(i) (none
// without), and the fit f as a line in the same colour over `fit_xs`.
void add_fitted_series(Axes& ax, int k, const std::string& label, const std::vector<double>& xs,
                       const std::vector<double>& fit_xs, const std::function<double(double)>& f,
                       const std::function<double(int)>& noise = {}, const std::function<double(int)>& yerr = {}) {
  Series pts;
  pts.label = label;
  pts.style = marker_style(k);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    pts.x.push_back(xs[i]);
    pts.y.push_back(noise ? f(xs[i]) + noise(static_cast<int>(i)) : f(xs[i]));
    if (yerr) pts.yerr.push_back(yerr(static_cast<int>(i)));
  }
  Series fit;
  fit.kind = SeriesKind::Fit;
  fit.style = line_style(k);
  for (double x : fit_xs) {
    fit.x.push_back(x);
    fit.y.push_back(f(x));
  }
  ax.series.push_back(pts);
  ax.series.push_back(fit);
}

Figure line_figure() {
  Figure f;
  f.name = "golden_line";
  auto& ax = f.panels.emplace_back();
  ax.x.label = "y  (d)";
  ax.y.label = "⟨v_y(y)v_y(0)⟩";
  std::vector<double> xs, fit_xs;
  for (int i = 0; i <= 12; ++i) xs.push_back(2.0 * i);
  for (int i = 0; i <= 60; ++i) fit_xs.push_back(0.4 * i);
  for (int k = 0; k < 3; ++k) {
    double lambda = 2.0 + 3.0 * k;
    add_fitted_series(
        ax, k, "λ = " + std::to_string(static_cast<int>(lambda)), xs, fit_xs,
        [&](double s) { return std::exp(-std::pow(s / lambda, 0.55)); },
        [](int i) { return (i % 2 ? 0.02 : -0.02) * (i > 0); }, [](int i) { return i == 0 ? 0.0 : 0.03; });
  }
  return f;
}

Figure log_figure() {
  Figure f;
  f.name = "golden_log";
  auto& ax = f.panels.emplace_back();
  ax.x = {"A − A_0  (d)", Scale::Log, {}, {}};
  ax.y = {"λ  (d)", Scale::Log, {}, {}};
  const double exponents[] = {-1.3, -1.6};
  std::vector<double> fit_xs;
  for (int i = 0; i <= 20; ++i) fit_xs.push_back(1.8 * std::pow(5.8 / 1.8, i / 20.0));
  for (int k = 0; k < 2; ++k)
    add_fitted_series(ax, k, k == 0 ? "λ (v_y),  exponent −1.3" : "τ (σ_{xy}),  exponent −1.6", {1.8, 2.8, 3.8, 4.8, 5.8},
                      fit_xs, [&](double x) { return (k ? 3.0 : 9.0) * std::pow(x, exponents[k]); });
  return f;
}

Figure map_figure() {
  Figure f;
  f.name = "golden_map";
  const int nx = 10, ny = 39;
  for (int panel = 0; panel < 2; ++panel) {
    auto& ax = f.panels.emplace_back();
    ax.x.label = "x  (d)";
    ax.y.label = "y  (d)";
    ax.tag = panel == 0 ? "(a)" : "(b)";
    Map m;
    m.nx = nx, m.ny = ny;
    m.x0 = 0, m.x1 = 20, m.y0 = 0, m.y1 = 78;
    m.diverging = panel == 1;
    m.colorbar_label = panel == 0 ? "σ_{yy}  (mg/d)" : "σ_{xy}  (mg/d)";
    m.field = panel == 0 ? "syy" : "sxy";
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        double x = 2.0 * ix + 1, y = 2.0 * iy + 1;
        double p = std::max(0.0, 40 * (72 - y) / 72);
        m.values.push_back(iy == ny - 1 ? NAN : panel == 0 ? p : 6 * (x - 10) / 10 * p / 40);
      }
    m.outlines.push_back({2, 34, 18, 70, ""});
    ax.title = panel == 0 ? "σ_{yy}" : "σ_{xy}";
    ax.map = m;
  }
  return f;
}

}  // namespace

TEST(PlotGolden, LinePlotWithErrorBarsAndLegend) { check_golden(line_figure(), "line_plot"); }
TEST(PlotGolden, LogLogPlotWithFits) { check_golden(log_figure(), "loglog_plot"); }
TEST(PlotGolden, ContourMapsWithColorbars) { check_golden(map_figure(), "contour_maps"); }

TEST(PlotGolden, ComparisonDetectsAChangedPlot) {
  // The tolerance must not hide a real change: a shifted curve fails it.
  Figure a = line_figure(), b = line_figure();
  for (Figure* f : {&a, &b}) f->panels[0].y.min = -0.2, f->panels[0].y.max = 1.4;  // same frame
  for (double& y : b.panels[0].series[0].y) y += 0.15;
  Image ia = render_figure(a, small_options()), ib = render_figure(b, small_options());
  ASSERT_EQ(ia.width, ib.width);
  ASSERT_EQ(ia.height, ib.height);
  Difference d = compare(ia, ib);
  EXPECT_TRUE(d.mean_abs >= 1.5 || d.frac_differ >= 0.005) << d.mean_abs << " " << d.frac_differ;
  Difference same = compare(ia, render_figure(a, small_options()));
  EXPECT_EQ(same.mean_abs, 0.0);  // rendering is deterministic
}
