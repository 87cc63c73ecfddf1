// Layout of dashboard frames over a grid of sizes from 640x360 to 3840x2160,
// landscape and portrait, for tall hoppers with one to three hopper panels:
// no two text or panel boxes overlap and all stay inside the frame, every
// colorbar's values increase upwards, the hopper keeps its aspect ratio, and
// the live plot panels' own texts do not overlap and stay in their cells.
// Log colorbars carry their major ticks at decades.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>

#include "render/movie/dashboard.h"
#include "render/movie/dashboard_layout.h"
#include "render/plot/plot_render.h"

using namespace hopperflow;
using namespace hopperflow::render;

namespace {

struct Size {
  int w, h;
};
const Size kSizes[] = {{640, 360},  {800, 450},   {1280, 720},  {1920, 1080}, {2560, 1440}, {3840, 2160},
                       {360, 640},  {450, 800},   {720, 1280},  {1080, 1920}, {2160, 3840}, {800, 1200},
                       {1200, 800}, {1000, 1000}, {1920, 1200}, {640, 480}};

DashboardSpec spec(Size s, double aspect, int fields, int plots) {
  DashboardSpec d;
  d.width = s.w, d.height = s.h;
  d.hopper_aspect = aspect;
  d.title = "paper — 2000 disks, opening A = 6 d";
  d.time_sample = "t = -1000.01  √(d/g)";
  d.plots = plots;
  HopperPanelSpec disks;
  disks.title = "collision frequency, over Δt = 0.5";
  disks.caption = "chains: links among the 10 % most colliding disks";
  disks.chain_legend = true;
  disks.bar.scale = {.colormap = "viridis", .lo = 3.2, .hi = 410, .log = true};
  disks.bar.label = "f_{coll}  (1/√(d/g))";
  d.hoppers.push_back(disks);
  const char* labels[] = {"v_y  (√(gd))", "σ_{yy}  (mg/d)", "σ_{xy}  (mg/d)"};
  const char* symbols[] = {"v_y", "σ_{yy}", "σ_{xy}"};
  const ColorScale scales[] = {{"magma", -1.62, -0.01, false}, {"magma", 2.5, 48.3, false}, {"coolwarm", -7.5, 7.5, false}};
  for (int k = 0; k < fields; ++k) {
    HopperPanelSpec p;
    p.title = std::string(symbols[k]) + ", mean over Δt = 1";
    p.caption = "vertical velocity; grey: no disk";
    p.bar.scale = scales[k];
    p.bar.band_edges = scales[k].band_edges(12);
    p.bar.label = labels[k];
    d.hoppers.push_back(p);
  }
  return d;
}

void check_layout(const DashboardLayout& lay, const DashboardSpec& s, const std::string& what) {
  const auto boxes = lay.boxes();
  for (const auto& [name, r] : boxes) {
    EXPECT_GE(r.x, -0.5) << what << ": " << name;
    EXPECT_GE(r.y, -0.5) << what << ": " << name;
    EXPECT_LE(r.right(), s.width + 0.5) << what << ": " << name;
    EXPECT_LE(r.bottom(), s.height + 0.5) << what << ": " << name;
  }
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size(); ++j)
      EXPECT_FALSE(boxes[i].second.overlaps(boxes[j].second))
          << what << ": " << boxes[i].first << " overlaps " << boxes[j].first;
  for (const auto& h : lay.hoppers) {
    EXPECT_NEAR(h.hopper.h / h.hopper.w, s.hopper_aspect, 1e-9) << what;
    ASSERT_GE(h.bar.ticks.size(), 2u) << what;
    for (std::size_t k = 1; k < h.bar.ticks.size(); ++k) {
      EXPECT_GT(h.bar.ticks[k], h.bar.ticks[k - 1]) << what;
      EXPECT_LT(h.bar.to_y(h.bar.ticks[k]), h.bar.to_y(h.bar.ticks[k - 1])) << what << ": colorbar not increasing upwards";
    }
    EXPECT_NEAR(h.bar.to_y(h.bar.lo), h.bar.bar.bottom(), 1e-9) << what;
    EXPECT_NEAR(h.bar.to_y(h.bar.hi), h.bar.bar.y, 1e-9) << what;
  }
}

LiveState fake_live() {
  LiveState s;
  s.ready = true;
  s.frames = 1000;
  s.t_begin = 30, s.t_end = 82.5;
  for (auto* sc : {&s.vy, &s.syy}) {
    for (int k = 0; k < 10; ++k) {
      sc->separation.push_back(2.0 * k);
      sc->C.push_back(std::exp(-std::pow(2.0 * k / 4.0, 0.55)));
      sc->C_err.push_back(0.03);
    }
    sc->fixed_beta.lambda = {4.1, 0.3, {}};
    sc->fixed_beta.beta = {0.55, 0, {}};
  }
  for (int k = 0; k <= 100; ++k) {
    s.sxy.lag.push_back(0.05 * k);
    s.sxy.C.push_back(std::exp(-0.05 * k));
    s.sxy.C_err.push_back(0.02);
  }
  s.sxy.tau_01 = {2.3, 0.1, {}};
  s.v_flow = {0.612, 0.011, {}};
  s.flux = {12.4, 0.5, {}};
  return s;
}

}  // namespace

TEST(DashboardLayout, NothingOverlapsAtAnySize) {
  plot::FontMeasure m;
  for (Size s : kSizes)
    for (double aspect : {3.0, 3.825, 1.2})
      for (int fields : {0, 1, 2})
        for (int plots : {0, 4}) {
          const DashboardSpec d = spec(s, aspect, fields, plots);
          const std::string what = fmt::format("{}x{} aspect {} fields {} plots {}", s.w, s.h, aspect, fields, plots);
          check_layout(layout_dashboard(d, m), d, what);
        }
}

TEST(DashboardLayout, LandscapeAndPortraitArrangeDifferently) {
  plot::FontMeasure m;
  const auto land = layout_dashboard(spec({1920, 1080}, 3.0, 1, 4), m);
  const auto port = layout_dashboard(spec({1080, 1920}, 3.0, 1, 4), m);
  EXPECT_TRUE(land.landscape);
  EXPECT_FALSE(port.landscape);
  ASSERT_EQ(land.plots.size(), 4u);
  ASSERT_EQ(port.plots.size(), 4u);
  // Landscape: plots right of the hoppers; portrait: below them.
  for (const auto& p : land.plots) EXPECT_GE(p.x, land.hoppers.back().panel.right());
  for (const auto& p : port.plots) EXPECT_GE(p.y, port.hoppers.back().panel.bottom());
  // The hoppers fill most of the height in landscape, more than half of the width in portrait.
  EXPECT_GT(land.hoppers[0].hopper.h, 0.75 * 1080);
  EXPECT_GT(port.hoppers[0].panel.w + port.hoppers[1].panel.w, 0.6 * 1080);
}

TEST(DashboardLayout, LiveplotTextsStayApartInsideTheirCells) {
  const LiveState live = fake_live();
  TimeSeries ts;
  for (int k = 0; k <= 200; ++k) {
    ts.t.push_back(0.5 * k);
    ts.outflow.push_back(12 + std::sin(0.1 * k));
    ts.v_flow.push_back(0.6 + 0.05 * std::cos(0.1 * k));
  }
  for (Size s : kSizes) {
    GlContext gl(s.w, s.h);
    SceneDesc scene;
    scene.width = 20;
    scene.height = 76.5;
    DashboardConfig cfg;
    cfg.spec = spec(s, scene.height / scene.width, 1, 4);
    cfg.views = {HopperViewStyle{}, HopperViewStyle{.field = FieldDraw::Map,
                                                    .field_scale = {"magma", -1.62, -0.01, false}}};
    cfg.max_separation = 18, cfg.max_lag = 5, cfg.t_first = 0, cfg.t_last = 100, cfg.outflow_max = 15,
    cfg.v_flow_max = 0.8, cfg.discard = 30;
    Dashboard board(gl, scene, cfg);
    DashboardFrame f{.time = 82.5, .disks = {}, .fields = {}, .overlay = {}, .live = &live, .series = &ts};
    const auto figs = board.plot_figures(f);
    const auto& cells = board.layout().plots;
    const std::string what = fmt::format("{}x{}", s.w, s.h);
    if (s.w >= 1280 && s.h >= 720) {
      EXPECT_EQ(cells.size(), 4u) << what;
    }
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const auto lay = board.plot_layout(figs[k], k);
      ASSERT_TRUE(lay.has_value()) << what << ": plot " << k << " does not fit its cell";
      EXPECT_TRUE(plot::overlapping_texts(*lay).empty()) << what << ": plot " << k;
      for (const auto& p : lay->panels)
        for (const auto& t : p.texts) {
          EXPECT_GE(t.box.x, cells[k].x - 1) << what << " " << t.markup;
          EXPECT_LE(t.box.right(), cells[k].right() + 1) << what << " " << t.markup;
          EXPECT_GE(t.box.y, cells[k].y - 1) << what << " " << t.markup;
          EXPECT_LE(t.box.bottom(), cells[k].bottom() + 1) << what << " " << t.markup;
        }
    }
  }
}

TEST(DashboardLayout, LogColorbarTicksAtDecades) {
  std::vector<double> major, minor;
  std::vector<std::string> labels;
  colorbar_ticks({.colormap = "viridis", .lo = 3.2, .hi = 4100, .log = true}, 800, 20, major, minor, labels);
  ASSERT_EQ(major.size(), 3u);
  for (double v : major) EXPECT_NEAR(std::log10(v), std::round(std::log10(v)), 1e-12) << v;
  EXPECT_EQ(labels[0], "10");
  EXPECT_EQ(labels[2], "1000");
  EXPECT_FALSE(minor.empty());
  for (double v : minor) EXPECT_GT(std::abs(std::log10(v) - std::round(std::log10(v))), 1e-3) << v;
  // A linear bar: 1-2-5 steps, ascending.
  colorbar_ticks({.colormap = "magma", .lo = -1.6, .hi = 0, .log = false}, 800, 20, major, minor, labels);
  ASSERT_GE(major.size(), 3u);
  for (std::size_t k = 1; k < major.size(); ++k) EXPECT_GT(major[k], major[k - 1]);
}
