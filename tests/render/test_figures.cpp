// The 13 paper figures from synthetic analysis results: all PNG+CSV pairs
// written, sweep-only figures skipped for one run, CSVs holding the plotted
// numbers, layouts free of overlapping or clipped labels, bad output dirs.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "render/figures/figures.h"
#include "render/image.h"
#include "render/plot/layout.h"
#include "render/plot/plot_render.h"
#include "figures_files.h"
#include "tests/support/synthetic_results.h"

namespace fs = std::filesystem;
using namespace hopperflow;
using namespace hopperflow::render;

namespace {

fs::path fresh_dir(const std::string& name) { return figtest::fresh_dir("figures_test_" + name); }
using figtest::slurp;

// Rows of a CSV (comment lines and the header dropped), split at commas.
std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

// (width, extra text scale) as `hopper figures --width W --scale S` sets them.
std::vector<std::pair<plot::RenderOptions, std::string>> user_sizes() {
  std::vector<std::pair<plot::RenderOptions, std::string>> out;
  for (auto [width, scale] : {std::pair{1200, 1.0}, {1200, 1.5}, {800, 1.0}, {2400, 1.0}}) {
    plot::RenderOptions opt;
    double k = width / 1200.0;
    opt.width = width;
    opt.map_panel_width = static_cast<int>(600 * k);
    opt.font_px *= k * scale;
    opt.line_px *= k * scale;
    opt.marker_px *= k * scale;
    out.emplace_back(opt, fmt::format("width {} scale {}", width, scale));
  }
  return out;
}


const figures::FigurePlan& plan_number(const std::vector<figures::FigurePlan>& plans, int n) {
  for (const auto& p : plans)
    if (p.number == n) return p;
  throw std::runtime_error("no plan");
}

}  // namespace

TEST(Figures, SweepMakesAllThirteenPngCsvPairs) {
  auto sweep = figtest::synthetic_sweep({4, 5, 6, 7, 8});
  auto plans = figures::plan_figures(sweep);
  ASSERT_EQ(plans.size(), 13u);
  for (const auto& p : plans) EXPECT_TRUE(p.figure.has_value()) << p.name << ": " << p.skipped;
  fs::path dir = fresh_dir("sweep");
  auto written = figures::write_figures(plans, dir, {});
  ASSERT_EQ(written.size(), 13u);
  for (const auto& w : written) {
    ASSERT_TRUE(fs::exists(w.image)) << w.image;
    ASSERT_TRUE(fs::exists(w.csv)) << w.csv;
    EXPECT_EQ(w.image.stem(), w.csv.stem());
    auto png = read_png(w.image);
    EXPECT_EQ(png.image.width, w.width);
    EXPECT_EQ(png.image.height, w.height);
    EXPECT_GE(png.image.width, 1200);
    // Not blank: a good share of the pixels is ink.
    std::size_t ink = 0;
    for (int y = 0; y < png.image.height; ++y)
      for (int x = 0; x < png.image.width; ++x) ink += png.image.at(x, y)[0] < 200;
    EXPECT_GT(ink, static_cast<std::size_t>(png.image.width) * png.image.height / 200) << w.image;
    EXPECT_FALSE(csv_rows(slurp(w.csv)).empty()) << w.csv;
  }
  EXPECT_TRUE(fs::exists(dir / "fig04_vx_autocorrelation.png"));
  EXPECT_TRUE(fs::exists(dir / "fig04_vx_autocorrelation.csv"));
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

TEST(Figures, CsvHoldsThePlottedNumbers) {
  auto sweep = figtest::synthetic_sweep({4, 6, 8});
  auto plans = figures::plan_figures(sweep);
  fs::path dir = fresh_dir("csv");
  figures::write_figures(plans, dir, {});

  // Fig 8: the v_y spatial correlation points of every run, plus fit lines.
  auto rows = csv_rows(slurp(dir / "fig08_vy_spatial_correlation.csv"));
  std::size_t data = 0, fit = 0;
  for (const auto& r : rows) (r[2] == "data" ? data : fit) += 1;
  EXPECT_EQ(data, 3u * 18u);
  EXPECT_GT(fit, 0u);
  const auto& vy = *sweep.runs.front().space(analysis::Quantity::vy, analysis::Axis::y);
  // Fastest flow (A = 8) is the first series; the A = 4 run's points appear with its own values.
  bool found = false;
  for (const auto& r : rows)
    if (r[2] == "data" && std::abs(std::stod(r[3]) - vy.separation[5]) < 1e-12 &&
        std::abs(std::stod(r[4]) - vy.C[5]) < 1e-12)
      found = true;
  EXPECT_TRUE(found);

  // Fig 4: log time axis, so no lag-0 point, every other lag present for each run.
  auto ac = csv_rows(slurp(dir / "fig04_vx_autocorrelation.csv"));
  EXPECT_EQ(ac.size(), 3u * 200u);
  for (const auto& r : ac) EXPECT_GT(std::stod(r[3]), 0.0);

  // Fig 1: one row per box with data; the empty top row of v_y is left out.
  auto maps = csv_rows(slurp(dir / "fig01_velocity_maps.csv"));
  const auto& g = sweep.runs.front().fields.grid;
  EXPECT_EQ(maps.size(), 2 * (g.size() - g.nx));

  // Fig 13: λ(v_y) against A − A0.
  auto pl = csv_rows(slurp(dir / "fig13_power_laws.csv"));
  int lambda_points = 0;
  for (const auto& r : pl)
    if (r[1] == "lambda_vy" && r[2] == "data") {
      double x = std::stod(r[3]), y = std::stod(r[4]);
      EXPECT_NEAR(y, 9.0 * std::pow(x, -1.3), 1e-9 * y);
      ++lambda_points;
    }
  EXPECT_EQ(lambda_points, 3);
}

TEST(Figures, SingleRunSkipsSweepOnlyFiguresWithAReason) {
  auto sweep = figtest::synthetic_sweep({5});
  auto plans = figures::plan_figures(sweep);
  ASSERT_EQ(plans.size(), 13u);
  for (int n : {3, 7, 11, 13}) {
    const auto& p = plan_number(plans, n);
    EXPECT_FALSE(p.figure.has_value()) << p.name;
    EXPECT_NE(p.skipped.find("openings"), std::string::npos) << p.skipped;
  }
  for (int n : {1, 2, 4, 5, 6, 8, 9, 10, 12}) EXPECT_TRUE(plan_number(plans, n).figure.has_value()) << n;
  fs::path dir = fresh_dir("single");
  auto written = figures::write_figures(plans, dir, {});
  EXPECT_EQ(written.size(), 9u);
  EXPECT_FALSE(fs::exists(dir / "fig07_tau_vs_inverse_flow.image"));
}

// A funnel run's maps carry its two walls (the boxes under them hold no
// disks); a flat-base run's maps carry none.
TEST(Figures, FunnelWallsAreDrawnOnTheMaps) {
  auto sweep = figtest::synthetic_sweep({5});
  auto flat = figures::plan_figures(sweep);
  ASSERT_TRUE(plan_number(flat, 1).figure.has_value());
  EXPECT_TRUE(plan_number(flat, 1).figure->panels[0].map->walls.empty());
  for (auto& r : sweep.runs) r.funnel_angle = 45;
  auto funnel = figures::plan_figures(sweep);
  for (int n : {1, 2}) {
    const auto& walls = plan_number(funnel, n).figure->panels[0].map->walls;
    ASSERT_EQ(walls.size(), 2u) << "figure " << n;
    const double w = sweep.runs[0].fields.grid.width, a = sweep.runs[0].opening, half = (w - a) / 2;
    EXPECT_NEAR(walls[0].first.x, half, 1e-12);  // from the left opening corner ...
    EXPECT_NEAR(walls[0].first.y, 0.0, 1e-12);
    EXPECT_NEAR(walls[0].second.x, 0.0, 1e-12);  // ... up to the side wall at h_f = half tan 45
    EXPECT_NEAR(walls[0].second.y, half, 1e-9);
    EXPECT_NEAR(walls[1].second.x, w, 1e-12);
  }
}

// Every run clogged (the analysis left them out of their ensembles): no
// figure, and each skip says why instead of "no fields in the analysis".
TEST(Figures, AllRunsCloggedSaysSo) {
  auto sweep = figtest::synthetic_sweep({5});
  sweep.runs[0].clogged_at = 12;
  sweep.ensembles[0].clogged = sweep.ensembles[0].members;
  sweep.ensembles[0].members.clear();
  auto plans = figures::plan_figures(sweep);
  ASSERT_EQ(plans.size(), 13u);
  for (const auto& p : plans) {
    EXPECT_FALSE(p.figure.has_value()) << p.name;
    EXPECT_NE(p.skipped.find("every run clogged"), std::string::npos) << p.name << ": " << p.skipped;
  }
}

TEST(Figures, NoOverlappingOrClippedLabels) {
  auto plans = figures::plan_figures(figtest::synthetic_sweep({4, 5, 6, 7, 8}));
  plot::FontMeasure measure;
  for (const auto& [opt, what] : user_sizes()) {
    for (const auto& p : plans) {
      auto lay = plot::layout_figure(*p.figure, opt, measure);
      auto clashes = plot::overlapping_texts(lay);
      for (const auto& [a, b] : clashes)
        ADD_FAILURE() << p.name << " (" << what << "): '" << a << "' overlaps '" << b << "'";
      for (const auto& panel : lay.panels) {
        auto check = [&](const plot::TextItem& t) {
          EXPECT_GE(t.box.x, 0) << p.name << " " << t.markup;
          EXPECT_GE(t.box.y, 0) << p.name << " " << t.markup;
          EXPECT_LE(t.box.right(), lay.width) << p.name << " " << t.markup;
          EXPECT_LE(t.box.bottom(), lay.height) << p.name << " " << t.markup;
        };
        for (const auto& t : panel.texts) check(t);
        for (const auto& e : panel.legend_entries) check(e.label);
        if (panel.has_legend) {
          EXPECT_GE(panel.legend.x, panel.plot.x) << p.name;
          EXPECT_LE(panel.legend.right(), panel.plot.right()) << p.name;
          EXPECT_GE(panel.legend.y, panel.plot.y) << p.name;
          EXPECT_LE(panel.legend.bottom(), panel.plot.bottom()) << p.name;
        }
      }
    }
  }
}

TEST(Figures, UnwritableOutputDirectoryIsAClearError) {
  auto plans = figures::plan_figures(figtest::synthetic_sweep({5}));
  fs::path file = fresh_dir("blocker");
  fs::create_directories(file.parent_path());
  { std::ofstream(file) << "not a directory"; }
  try {
    figures::write_figures(plans, file / "figs", {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  fs::remove(file);
}

namespace {

// Pixel boxes of every data point's marker and error bar in a laid-out line
// panel (what a legend must not cover), computed here from the series.
std::vector<plot::Rect> data_boxes(const plot::Axes& ax, const plot::PanelLayout& p, double marker_r) {
  std::vector<plot::Rect> boxes;
  for (const auto& s : ax.series) {
    if (s.kind == plot::SeriesKind::Fit) continue;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!p.x.in_range(s.x[i]) || !p.y.in_range(s.y[i])) continue;
      double x = p.x.to_px(s.x[i]), y = p.y.to_px(s.y[i]);
      if (s.style.marker != plot::Marker::None) boxes.push_back({x - marker_r, y - marker_r, 2 * marker_r, 2 * marker_r});
      if (i < s.yerr.size() && s.yerr[i] > 0) {
        double top = std::max(p.plot.y, p.y.to_px(s.y[i] + s.yerr[i]));
        double bottom = std::min(p.plot.bottom(), p.y.to_px(std::max(s.y[i] - s.yerr[i], p.y.lo)));
        boxes.push_back({x - 1, top, 2, bottom - top});
      }
    }
  }
  return boxes;
}

}  // namespace

// The slowest flow's v_y correlation stays above 1/e in the region: Fig. 12
// still draws it, scaled by the fit's λ (its 1/e point), and says so.
TEST(Figures, ScaledCorrelationDrawsEveryFlowWithAFallbackLength) {
  auto sweep = figtest::synthetic_sweep({4, 5, 6, 7, 8});
  const double nan = analysis::kNaN;
  // The slowest flow is A = 4 (runs are sorted by opening).
  auto& slow = sweep.runs.front();
  ASSERT_EQ(slow.opening, 4);
  for (auto& s : slow.spatial)
    if (s.quantity == analysis::Quantity::vy) s.y_1e = {nan, nan, "C stays above 1/e in the region"};
  sweep.ensembles.front().y_s = {nan, nan, "C stays above 1/e in the region"};
  auto plans = figures::plan_figures(sweep);
  const auto& fig = *plan_number(plans, 12).figure;
  const auto& series = fig.panels[0].series;
  ASSERT_EQ(series.size(), sweep.runs.size()) << "every run appears in Fig. 12";
  const auto& last = series.back();  // fastest first: the slowest is last
  EXPECT_NE(last.label.find("λ of the fit"), std::string::npos) << last.label;
  const auto* vy = slow.space(analysis::Quantity::vy, analysis::Axis::y);
  EXPECT_NEAR(last.x[3], vy->separation[3] / vy->fixed_beta.lambda.value, 1e-12);
  for (std::size_t i = 0; i + 1 < series.size(); ++i)
    EXPECT_EQ(series[i].label.find("y_s ="), std::string::npos) << series[i].label;

  // Without a converged fit either: the 0.4 crossing, named in the legend.
  for (auto& s : slow.spatial)
    if (s.quantity == analysis::Quantity::vy) s.fixed_beta.converged = false;
  auto again = figures::plan_figures(sweep);
  const auto& s2 = plan_number(again, 12).figure->panels[0].series;
  ASSERT_EQ(s2.size(), sweep.runs.size());
  EXPECT_NE(s2.back().label.find("0.4 crossing"), std::string::npos) << s2.back().label;
  EXPECT_NEAR(s2.back().x[3], vy->separation[3] / sweep.ensembles.front().lambda_04_y[1].value, 1e-12);
}

// Legends of the per-flow-rate figures give v_flow with its unit.
TEST(Figures, FlowRateLegendsCarryTheirUnit) {
  auto plans = figures::plan_figures(figtest::synthetic_sweep({4, 6, 8}));
  for (int n : {4, 5, 6, 8, 9, 10, 12}) {
    int labelled = 0;
    for (const auto& s : plan_number(plans, n).figure->panels[0].series) {
      if (s.label.empty()) continue;
      ++labelled;
      EXPECT_NE(s.label.find("v_{flow} = "), std::string::npos) << n << ": " << s.label;
      EXPECT_NE(s.label.find("√(gd)"), std::string::npos) << n << ": " << s.label;
    }
    EXPECT_EQ(labelled, 3) << "figure " << n;
  }
}

// The autocorrelation figures carry the tables' C_err.
TEST(Figures, AutocorrelationFiguresCarryTheErrors) {
  auto sweep = figtest::synthetic_sweep({4, 6, 8});
  auto plans = figures::plan_figures(sweep);
  for (int n : {4, 5, 6}) {
    for (const auto& s : plan_number(plans, n).figure->panels[0].series) {
      ASSERT_EQ(s.yerr.size(), s.x.size()) << n;
      for (double e : s.yerr) EXPECT_DOUBLE_EQ(e, 0.01) << n;  // tests/support/synthetic_results.h: C_err = 0.01
    }
  }
  fs::path dir = fresh_dir("errors");
  figures::write_figures(plans, dir, {});
  for (const auto& r : csv_rows(slurp(dir / "fig05_vy_autocorrelation.csv")))
    EXPECT_EQ(r.at(5), "0.01") << "yerr column of the CSV";
}

// No legend covers a data point or an error bar, at every size users use.
TEST(Figures, LegendsCoverNoDataOrErrorBar) {
  for (const auto& openings : {std::vector<double>{4, 5, 6, 7, 8}, std::vector<double>{4.5, 6}}) {
    auto plans = figures::plan_figures(figtest::synthetic_sweep(openings));
    plot::FontMeasure measure;
    for (const auto& [opt, what] : user_sizes())
      for (const auto& p : plans) {
        if (!p.figure) continue;
        auto lay = plot::layout_figure(*p.figure, opt, measure);
        for (std::size_t i = 0; i < lay.panels.size(); ++i) {
          const auto& panel = lay.panels[i];
          if (!panel.has_legend) continue;
          for (const auto& box : data_boxes(p.figure->panels[i], panel, opt.marker_px / 2))
            EXPECT_FALSE(box.overlaps(panel.legend)) << p.name << " (" << what << "): legend covers data at ("
                                                     << box.x << ", " << box.y << ")";
        }
      }
  }
}

// Every data point with its marker sits inside the frame, clear of the spines.
TEST(Figures, DataSitInsideTheAxesWithAMargin) {
  auto plans = figures::plan_figures(figtest::synthetic_sweep({4, 5, 6, 7, 8}));
  plot::FontMeasure measure;
  for (const auto& [opt, what] : user_sizes())
    for (const auto& p : plans) {
      auto lay = plot::layout_figure(*p.figure, opt, measure);
      for (std::size_t i = 0; i < lay.panels.size(); ++i) {
        const auto& ax = p.figure->panels[i];
        if (ax.map) continue;
        const auto& panel = lay.panels[i];
        for (const auto& s : ax.series) {
          if (s.kind == plot::SeriesKind::Fit) continue;
          for (std::size_t k = 0; k < std::min(s.x.size(), s.y.size()); ++k) {
            ASSERT_TRUE(panel.x.in_range(s.x[k]) && panel.y.in_range(s.y[k])) << p.name << " point " << k;
            double x = panel.x.to_px(s.x[k]), y = panel.y.to_px(s.y[k]);
            double r = s.style.marker == plot::Marker::None ? 0.0 : opt.marker_px / 2;
            double clear = std::min({x - panel.plot.x, panel.plot.right() - x, y - panel.plot.y,
                                     panel.plot.bottom() - y}) - r;
            EXPECT_GT(clear, 0.005 * panel.plot.w) << p.name << " (" << what << ") " << s.csv_name << " point " << k;
          }
        }
      }
    }
}

// Fig. 13 names A₀ and its axes end near the data; Figs. 1–2 name the run they map.
TEST(Figures, PowerLawsShowA0AndMapsNameTheirRun) {
  auto sweep = figtest::synthetic_sweep({4, 5, 6, 7, 8});
  auto plans = figures::plan_figures(sweep);
  const auto& fig13 = *plan_number(plans, 13).figure;
  EXPECT_NE(fig13.panels[0].legend_title.find("A_0 = 2.20"), std::string::npos) << fig13.panels[0].legend_title;
  plot::FontMeasure measure;
  auto lay = plot::layout_figure(fig13, {}, measure);
  double lo = 1.8, hi = 5.8;  // A − A₀ of the runs
  EXPECT_GT(lay.panels[0].x.lo, lo / 1.25);
  EXPECT_LT(lay.panels[0].x.hi, hi * 1.25);
  for (int n : {1, 2}) {
    const auto& title = plan_number(plans, n).figure->title;
    EXPECT_NE(title.find("A = 4 d"), std::string::npos) << title;  // the slowest flow
    EXPECT_NE(title.find("v_{flow} = 0.59 √(gd)"), std::string::npos) << title;
    EXPECT_NE(title.find("synthetic\\_A4"), std::string::npos) << title;  // the file name, shown literally
  }
}

// Fig. 3's legend finds room without stretching the axis far above the data.
TEST(Figures, MomentumBalanceHasNoEmptyBandForItsLegend) {
  auto plans = figures::plan_figures(figtest::synthetic_sweep({4, 5, 6, 7, 8}));
  const auto& fig = *plan_number(plans, 3).figure;
  plot::FontMeasure measure;
  auto lay = plot::layout_figure(fig, {}, measure);
  double top = -INFINITY, bottom = INFINITY;
  for (const auto& s : fig.panels[0].series)
    for (std::size_t i = 0; i < s.y.size(); ++i)
      top = std::max(top, s.y[i] + s.yerr[i]), bottom = std::min(bottom, s.y[i] - s.yerr[i]);
  EXPECT_LT(lay.panels[0].y.hi - top, 0.15 * (top - bottom)) << "y axis ends at " << lay.panels[0].y.hi;
}
