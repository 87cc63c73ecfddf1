// SVG and PDF output checked with real readers: the SVG parses as XML
// (python3's xml.etree) and holds the labels as <text>; the PDF is accepted
// by poppler (pdfinfo), its text extracts (pdftotext), and its raster
// (pdftoppm at 96 dpi = the layout's pixels) matches the PNG.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "render/image.h"
#include "render/plot/figure_file.h"
#include "render/plot/plot_render.h"
#include "figures_files.h"

namespace fs = std::filesystem;
using namespace hopperflow;
using namespace hopperflow::render;
using namespace hopperflow::render::plot;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path dir = hopperflow::figtest::fresh_dir("plot_vector_" + name);
  fs::create_directories(dir);
  return dir;
}
using hopperflow::figtest::slurp;

int run(const std::string& cmd) { return std::system((cmd + " > /dev/null 2>&1").c_str()); }

// Error bars, a legend, fits, sub/superscripts, a log axis: what the paper's line figures use.
Figure line_figure() {
  Figure f;
  f.name = "vector_line";
  f.title = "run A5\\_seed1:  A = 5 d";
  auto& ax = f.panels.emplace_back();
  ax.x = {"t  (√(d/g))", Scale::Log, {}, {}};
  ax.y.label = "⟨σ_{xy}(t)σ_{xy}(0)⟩";
  for (int k = 0; k < 3; ++k) {
    Series s;
    s.label = fmt::format("v_{{flow}} = {:.2f} √(gd)", 0.4 + 0.3 * k);
    s.style = k == 2 ? marker_style(k, true) : line_style(k);
    s.error_band = k != 2;
    for (int i = 1; i <= 60; ++i) {
      double t = 0.05 * i;
      s.x.push_back(t);
      s.y.push_back(std::exp(-std::pow(t / (0.3 + 0.2 * k), 0.7)));
      s.yerr.push_back(0.03);
    }
    ax.series.push_back(s);
  }
  return f;
}

Figure map_figure() {
  Figure f;
  f.name = "vector_map";
  for (int panel = 0; panel < 2; ++panel) {
    auto& ax = f.panels.emplace_back();
    ax.x.label = "x  (d)";
    ax.y.label = "y  (d)";
    ax.tag = panel ? "(b)" : "(a)";
    ax.title = panel ? "σ_{xy}" : "σ_{yy}";
    Map m;
    m.nx = 10, m.ny = 39, m.x1 = 20, m.y1 = 78;
    m.diverging = panel == 1;
    m.colorbar_label = panel ? "σ_{xy}  (mg/d)" : "σ_{yy}  (mg/d)";
    for (int iy = 0; iy < m.ny; ++iy)
      for (int ix = 0; ix < m.nx; ++ix) {
        double x = 2.0 * ix + 1, y = 2.0 * iy + 1;
        m.values.push_back(panel ? 6 * (x - 10) / 10 * (78 - y) / 78 : 40 * (78 - y) / 78);
      }
    m.outlines.push_back({2, 34, 18, 70, ""});
    ax.map = m;
  }
  return f;
}

struct Difference {
  double mean_abs = 0;     // mean |Δ| over RGB, 0..255
  double frac_differ = 0;  // share of pixels with a channel off by more than 96
};

Difference compare_rgb(const Image& a, const Image& b) {
  Difference d;
  int w = std::min(a.width, b.width), h = std::min(a.height, b.height);
  double sum = 0;
  std::size_t differ = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int worst = 0;
      for (int c = 0; c < 3; ++c) {
        int delta = std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c]));
        sum += delta;
        worst = std::max(worst, delta);
      }
      differ += worst > 96;
    }
  d.mean_abs = sum / (3.0 * w * h);
  d.frac_differ = static_cast<double>(differ) / (static_cast<double>(w) * h);
  return d;
}

}  // namespace

TEST(PlotVector, FormatNames) {
  EXPECT_EQ(parse_file_format("PDF"), FileFormat::Pdf);
  EXPECT_EQ(parse_file_format("svg"), FileFormat::Svg);
  EXPECT_EQ(parse_file_format("png"), FileFormat::Png);
  EXPECT_THROW(parse_file_format("eps"), Error);
  EXPECT_STREQ(file_extension(FileFormat::Svg), "svg");
}

TEST(PlotVector, SvgIsXmlWithTheLabelsAsText) {
  fs::path dir = fresh_dir("svg");
  auto size = write_figure(line_figure(), {}, FileFormat::Svg, dir / "line.svg", {{"caption", "a test & figure"}});
  ASSERT_TRUE(fs::exists(dir / "line.svg"));
  EXPECT_FALSE(fs::exists(dir / "line.svg.tmp"));
  std::string svg = slurp(dir / "line.svg");
  EXPECT_NE(svg.find(fmt::format("viewBox=\"0 0 {} {}\"", size.width, size.height)), std::string::npos);
  // A real XML parser reads it and finds the labels as text elements.
  std::ofstream(dir / "check.py") << R"(import sys, xml.etree.ElementTree as ET
ns = {'s': 'http://www.w3.org/2000/svg'}
root = ET.parse(sys.argv[1]).getroot()
texts = [t.text for t in root.iter('{http://www.w3.org/2000/svg}text')]
want = ['t  (√(d/g))', 'flow', ' = 0.40 √(gd)', 'run A5_seed1:  A = 5 d', 'xy']
missing = [w for w in want if w not in texts]
sys.exit(1 if missing or root.find('s:title', ns).text != 'a test & figure' else 0)
)";
  EXPECT_EQ(run(fmt::format("python3 {} {}", (dir / "check.py").string(), (dir / "line.svg").string())), 0) << svg.substr(0, 2000);
  // The maps embed their colour bands as images; the isolines and frame stay vectors.
  write_figure(map_figure(), {}, FileFormat::Svg, dir / "map.svg");
  std::string map = slurp(dir / "map.svg");
  EXPECT_NE(map.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(map.find("<line "), std::string::npos);
  EXPECT_EQ(run(fmt::format("python3 -c \"import xml.etree.ElementTree as E; E.parse('{}')\"", (dir / "map.svg").string())), 0);
}

TEST(PlotVector, PdfIsReadByPopplerAndMatchesThePng) {
  fs::path dir = fresh_dir("pdf");
  for (const auto& fig : {line_figure(), map_figure()}) {
    fs::path pdf = dir / (fig.name + ".pdf"), png = dir / (fig.name + ".png");
    auto size = write_figure(fig, {}, FileFormat::Pdf, pdf, {{"caption", fig.name}});
    write_figure(fig, {}, FileFormat::Png, png);
    ASSERT_EQ(run("pdfinfo " + pdf.string()), 0) << pdf;
    ASSERT_EQ(run(fmt::format("pdfinfo {} | grep -q '^Pages: *1$'", pdf.string())), 0);
    // The labels are text: pdftotext gets them back.
    ASSERT_EQ(run(fmt::format("pdftotext {} {}", pdf.string(), (dir / (fig.name + ".txt")).string())), 0);
    std::string text = slurp(dir / (fig.name + ".txt"));
    EXPECT_NE(text.find(fig.name == "vector_line" ? "(√(d/g))" : "(mg/d)"), std::string::npos) << text;
    // 96 dpi gives one raster pixel per layout pixel (0.75 pt each).
    ASSERT_EQ(run(fmt::format("pdftoppm -r 96 -png -singlefile {} {}", pdf.string(), (dir / (fig.name + "_pdf")).string())), 0);
    Image raster = read_png(dir / (fig.name + "_pdf.png")).image;
    Image ref = read_png(png).image;
    EXPECT_NEAR(raster.width, size.width, 1);
    EXPECT_NEAR(raster.height, size.height, 1);
    Difference d = compare_rgb(raster, ref);
    EXPECT_LT(d.mean_abs, 4.0) << fig.name;
    EXPECT_LT(d.frac_differ, 0.01) << fig.name;
    fmt::print("{}: PDF raster vs PNG: mean |Δ| {:.2f} / 255, {:.3f} % of pixels off by > 96\n", fig.name, d.mean_abs,
               100 * d.frac_differ);
  }
}

TEST(PlotVector, UnwritablePathIsAClearError) {
  fs::path dir = fresh_dir("bad");
  for (auto format : {FileFormat::Svg, FileFormat::Pdf}) {
    try {
      write_figure(line_figure(), {}, format, dir / "missing" / "x.pdf");
      FAIL() << "expected an error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
    }
  }
}
