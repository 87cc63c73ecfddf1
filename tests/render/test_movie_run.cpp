// `hopper render` end to end on a synthetic run file written with
// io::RunWriter: the movie has one frame per point of the time grid (decoded
// back: frame count, duration, PSNR against the frames as rendered), the
// colour ranges follow the documented rule from the whole run and are the
// same for a movie and a snapshot, the live panels' last frame equals
// `hopper analyze` of the same frames, the panel table is written beside the
// movie, and bad input fails clearly without leaving a file under the output name.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "analysis/results.h"
#include "core/error.h"
#include "decode.h"
#include "io/run_writer.h"
#include "render/movie/movie.h"
#include "scene/scene_parser.h"
#include "test_util.h"

using namespace hopperflow;
using namespace hopperflow::render;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() { return hopperflow::testing::temp_dir("movie_test"); }

constexpr int kDisks = 40;
constexpr int kFrames = 300;

SceneDesc scene(int pairs_every) {
  return scene::parse_scene_text(
      "version = 1\nname = \"moviescene\"\n[particles]\nn = 40\n[box]\nwidth = 10\nheight = 20\n"
      "[hopper]\nopening = 3\n[run]\nduration = 30.0\ntau = 0.1\nseed = 3\n"
      "[output]\ntrajectory_every = 2\npairs_every = " + std::to_string(pairs_every) +
          "\n[analysis]\ndiscard = 1\nregion_y = [5, 15]\n",
      "moviescene.toml");
}

// A deterministic normal-ish number (sum of three uniforms), the same on every machine.
struct Noise {
  std::uint64_t s = 88172645463325252ull;
  double uniform() {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  }
  double normal() { return uniform() + uniform() + uniform() - 1.5; }
};

// Disk i away from the side walls collides (i % 20 + 1) times in every
// window: frequency (i % 20 + 1) / tau, a span of 20 (more than a decade: log
// scale); the disks next to the walls 100 times (outside the bulk's range). v_y, σ_yy and σ_xy are
// noise correlated along y (an AR(1) chain up each column) and in time.
fs::path write_run(const std::string& name, int pairs_every) {
  const SceneDesc s = scene(pairs_every);
  const auto path = temp_dir() / name;
  std::vector<double> radius(kDisks);
  std::vector<int> species(kDisks);
  for (int i = 0; i < kDisks; ++i) radius[i] = i % 2 ? 0.6 : 0.5, species[i] = i % 2;
  io::RunWriter w(path, s, radius, species);
  const FieldGrid grid = FieldGrid::make(s.field_box, s.width, s.height);
  Noise noise;
  std::vector<double> prev_vy(grid.size(), 0.0), prev_s(grid.size(), 0.0), prev_x(grid.size(), 0.0);
  std::uint64_t exits = 0;
  for (int k = 0; k < kFrames; ++k) {
    Frame f;
    f.index = k;
    f.tau = s.tau;
    f.time = k * s.tau;
    f.grid = grid;
    for (int i = 0; i < kDisks; ++i) {
      f.position.push_back({1.0 + 1.1 * (i % 8), 1.0 + 1.1 * (i / 8) + 0.001 * k});
      f.velocity.push_back({0, -0.1});
      const double x = 1.0 + 1.1 * (i % 8);
      f.collisions.push_back(static_cast<std::uint32_t>(x > 2 && x < 8 ? i % 20 + 1 : 100));
    }
    for (std::uint32_t i = 0; i + 1 < kDisks; ++i) f.pairs.push_back({i, i + 1, 1 + i % 5});
    f.fields.resize(grid.size());
    for (int ix = 0; ix < grid.nx; ++ix) {
      double a = 0, b = 0, c = 0;
      for (int iy = 0; iy < grid.ny; ++iy) {
        const auto box = grid.index(ix, iy);
        a = 0.7 * a + noise.normal(), b = 0.8 * b + noise.normal(), c = 0.5 * c + noise.normal();
        prev_vy[box] = 0.6 * prev_vy[box] + 0.1 * a;
        prev_s[box] = 0.6 * prev_s[box] + b;
        prev_x[box] = 0.8 * prev_x[box] + 0.3 * c;
        f.fields.count[box] = 3;
        f.fields.vy[box] = -0.5 - 0.05 * ix + prev_vy[box];
        f.fields.phi[box] = 0.8;
        f.fields.syy[box] = 20 + prev_s[box];
        f.fields.sxx[box] = 15 + prev_s[box];
        f.fields.sxy[box] = prev_x[box] + (ix < grid.nx / 2 ? -1.0 : 1.0);
      }
    }
    exits += k % 3 == 0;
    f.diag.exits = exits;
    w.append(f);
  }
  io::RunStatus st;
  st.complete = true;
  st.frames = kFrames;
  st.sim_time = kFrames * s.tau;
  w.finish(st);
  return path;
}

const fs::path& shared_run() {
  static const fs::path p = write_run("shared.h5", 1);
  return p;
}

MovieOptions small(const fs::path& out) {
  MovieOptions o;
  o.output = out;
  o.width = 640;
  o.height = 360;
  o.fps = 10;
  o.frames_per_time = 5;
  return o;
}

double psnr(const Image& a, const Image& b) {
  double se = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixels.size(); i += 4)
    for (int c = 0; c < 3; ++c, ++n) {
      const double d = double(a.pixels[i + c]) - double(b.pixels[i + c]);
      se += d * d;
    }
  return 10 * std::log10(255.0 * 255.0 / (se / n));
}

}  // namespace

TEST(MovieRun, ColourRangesFollowTheRunRule) {
  io::RunReader run(shared_run());
  auto opt = small(temp_dir() / "rule.mp4");
  opt.t0 = 4;
  opt.t1 = 6;
  opt.fields = {"vy", "sxy", "syy"};
  const MovieReport rep = render_movie(run, opt);
  // Bulk disks (x in (2, 8)): frequencies (i % 20 + 1) / 0.1 over the run; 2nd-98th percentile, log (span 20).
  std::vector<double> f;
  for (int i = 0; i < kDisks; ++i) {
    const double x = 1.0 + 1.1 * (i % 8);
    if (x > 2 && x < 8) f.push_back((i % 20 + 1) / 0.1);
  }
  std::sort(f.begin(), f.end());
  // Each sampled frame repeats the same values: the percentiles are the lowest or second lowest, the highest or
  // second highest; the wall disks (1000 per unit time) are left out.
  const std::size_t n = f.size();
  EXPECT_TRUE(rep.colors.disks.log);
  EXPECT_TRUE(rep.colors.disks.lo == f[0] || rep.colors.disks.lo == f[1]) << rep.colors.disks.lo;
  EXPECT_TRUE(rep.colors.disks.hi == f[n - 1] || rep.colors.disks.hi == f[n - 2]) << rep.colors.disks.hi;
  ASSERT_EQ(rep.colors.fields.size(), 3u);
  // v_y is negative everywhere: one-signed, sequential. σ_xy has both signs: diverging, symmetric.
  EXPECT_FALSE(rep.colors.fields[0].diverging);
  EXPECT_LT(rep.colors.fields[0].scale.hi, 0);
  EXPECT_EQ(rep.colors.fields[0].scale.colormap, "magma");
  EXPECT_TRUE(rep.colors.fields[1].diverging);
  EXPECT_NEAR(rep.colors.fields[1].scale.hi, -rep.colors.fields[1].scale.lo, 1e-12);
  EXPECT_EQ(rep.colors.fields[1].scale.colormap, "coolwarm");
  EXPECT_FALSE(rep.colors.fields[2].diverging);
  EXPECT_GT(rep.colors.fields[2].scale.lo, 10);
}

TEST(MovieRun, MovieAndSnapshotOfARunShareTheirColours) {
  io::RunReader run(shared_run());
  auto opt = small(temp_dir() / "share.mp4");
  opt.t0 = 2;
  opt.t1 = 3;
  opt.fields = {"vy", "sxy"};
  const MovieReport movie = render_movie(run, opt);
  auto other = opt;
  other.t0 = 20;
  other.t1 = 22;
  other.output = temp_dir() / "share2.mp4";
  const MovieReport movie2 = render_movie(run, other);
  const auto png = temp_dir() / "share.png";
  const MovieReport snap = render_snapshot(run, 25.0, png, opt);
  for (const MovieReport* r : {&movie2, &snap}) {
    EXPECT_EQ(describe(r->colors.disks), describe(movie.colors.disks));
    for (std::size_t k = 0; k < movie.colors.fields.size(); ++k)
      EXPECT_EQ(describe(r->colors.fields[k].scale), describe(movie.colors.fields[k].scale));
  }
  const PngFile p = read_png(png);
  EXPECT_EQ(p.text.at("disk_colors"), describe(movie.colors.disks));
  EXPECT_EQ(p.text.at("field_colors:sxy"), describe(movie.colors.fields[1].scale));
  // The same ranges in the movie's side table.
  std::ifstream in(movie.table_json);
  const auto j = nlohmann::json::parse(in);
  EXPECT_DOUBLE_EQ(j["colors"]["disks"]["lo"].get<double>(), movie.colors.disks.lo);
  EXPECT_DOUBLE_EQ(j["colors"]["disks"]["hi"].get<double>(), movie.colors.disks.hi);
  EXPECT_EQ(j["colors"]["disks"]["scale"], "log");
  EXPECT_DOUBLE_EQ(j["colors"]["fields"]["sxy"]["hi"].get<double>(), movie.colors.fields[1].scale.hi);
}

TEST(MovieRun, DecodedMovieMatchesTheRenderedFrames) {
  io::RunReader run(shared_run());
  auto opt = small(temp_dir() / "movie.mp4");
  opt.t0 = 10.4;
  opt.t1 = 13.4;  // grid 10.4, 10.6, ..., 13.4: 16 frames
  opt.crf = 18;
  const MovieReport rep = render_movie(run, opt);
  EXPECT_EQ(rep.frames, 16);
  EXPECT_NE(rep.renderer.find("llvmpipe"), std::string::npos);
  auto frames = opt;
  frames.codec = Codec::PNG;
  frames.output = temp_dir() / "frames";
  render_movie(run, frames);
  const auto d = hopperflow::testing::decode(opt.output);
  ASSERT_EQ(d.frames.size(), 16u);
  EXPECT_NEAR(d.duration, 1.6, 0.15);
  EXPECT_EQ(d.frames[0].width, 640);
  for (std::size_t k = 0; k < d.frames.size(); ++k) {
    const Image want = read_png(frames.output / fmt::format("frame_{:06d}.png", k)).image;
    EXPECT_GE(psnr(d.frames[k], want), 30.0) << "frame " << k;
  }
  EXPECT_FALSE(fs::exists(temp_path_for(opt.output)));
}

TEST(MovieRun, LastLiveFrameIsTheAnalysisOfTheRun) {
  io::RunReader run(shared_run());
  auto opt = small(temp_dir() / "live.mp4");
  opt.t0 = 28;  // to the last stored positions (29.8: on the 0.2 grid)
  const MovieReport rep = render_movie(run, opt);
  std::ifstream in(rep.table_json);
  const auto j = nlohmann::json::parse(in);
  const auto& last = j["frames"].back();
  const analysis::RunAnalysis a = analysis::analyze_run(run, {});
  EXPECT_NEAR(last["live_t_end"].get<double>(), a.t_end, 1e-9);
  EXPECT_EQ(last["live_frames"].get<std::int64_t>(), a.frames);
  auto same = [](const nlohmann::json& got, const analysis::Value& want, const char* what) {
    ASSERT_TRUE(want.available()) << what << ": " << want.note;
    EXPECT_NEAR(got["value"].get<double>(), want.value, 1e-9 * std::abs(want.value)) << what;
    EXPECT_NEAR(got["error"].get<double>(), want.error, 1e-9 * std::abs(want.error) + 1e-15) << what;
  };
  same(last["lambda_vy"], a.space(analysis::Quantity::vy, analysis::Axis::y)->fixed_beta.lambda, "lambda(vy)");
  same(last["lambda_syy"], a.space(analysis::Quantity::syy, analysis::Axis::y)->fixed_beta.lambda, "lambda(syy)");
  same(last["tau_sxy"], a.autocorr(analysis::Quantity::sxy)->tau_01, "tau(sxy)");
  same(last["v_flow"], a.v_flow, "v_flow");
  same(last["flux"], a.flux, "flux");
  // Earlier frames accumulate fewer windows.
  EXPECT_LT(j["frames"][0]["live_frames"].get<std::int64_t>(), a.frames);
}

TEST(MovieRun, PanelTableHasOneRowPerFrame) {
  io::RunReader run(shared_run());
  auto opt = small(temp_dir() / "table.mp4");
  opt.t0 = 5;
  opt.t1 = 7;
  const MovieReport rep = render_movie(run, opt);
  EXPECT_EQ(rep.table_csv, temp_dir() / "table.panels.csv");
  std::ifstream in(rep.table_csv);
  std::string line;
  int rows = 0, comments = 0;
  std::string header;
  while (std::getline(in, line)) {
    if (line.starts_with("#")) ++comments;
    else if (header.empty()) header = line;
    else ++rows;
  }
  EXPECT_EQ(rows, rep.frames);
  EXPECT_GE(comments, 3);
  EXPECT_NE(header.find("lambda_vy_d"), std::string::npos);
}

TEST(MovieRun, SnapshotPngCarriesSceneAndTime) {
  io::RunReader run(shared_run());
  auto opt = small(temp_dir() / "unused.mp4");
  opt.width = 641;  // rounded up to even
  const auto png = temp_dir() / "snap.png";
  render_snapshot(run, 2.05, png, opt);
  const PngFile p = read_png(png);
  EXPECT_EQ(p.image.width, 642);
  EXPECT_EQ(p.text.at("scene"), "moviescene");
  EXPECT_NEAR(std::stod(p.text.at("time")), 2.0, 1e-9);  // nearest trajectory frame (every 2nd: 0.2 apart)
  EXPECT_EQ(p.text.at("frame"), "20");
}

// One golden frame per layout orientation, compared with a tolerance.
// HOPPER_UPDATE_GOLDEN=1 writes them and skips the comparison; look at
// tests/render/golden/dashboard_*.png after an intended change.
TEST(MovieRun, GoldenDashboardFrames) {
  io::RunReader run(shared_run());
  for (auto [w, h, name] : {std::tuple{800, 450, "dashboard_landscape.png"}, std::tuple{450, 800, "dashboard_portrait.png"}}) {
    auto opt = small(temp_dir() / "unused.mp4");
    opt.width = w;
    opt.height = h;
    opt.fields = {"vy"};
    const auto png = temp_dir() / name;
    render_snapshot(run, 20.0, png, opt);
    const Image img = read_png(png).image;
    const auto golden = fs::path(HOPPER_GOLDEN_DIR) / name;
    if (const char* up = std::getenv("HOPPER_UPDATE_GOLDEN"); up && std::string(up) == "1") {
      write_png(golden, img);
      continue;
    }
    ASSERT_TRUE(fs::exists(golden)) << golden << " missing (HOPPER_UPDATE_GOLDEN=1 creates it)";
    const Image want = read_png(golden).image;
    ASSERT_EQ(want.width, img.width);
    ASSERT_EQ(want.height, img.height);
    const auto diff = hopperflow::testing::golden_difference(img, want);
    EXPECT_LT(diff.mean, 1.0) << name;
    EXPECT_LT(diff.off_fraction, 0.005) << name;
  }
  if (const char* up = std::getenv("HOPPER_UPDATE_GOLDEN"); up && std::string(up) == "1")
    GTEST_SKIP() << "wrote the golden dashboards; nothing compared";
}

TEST(MovieRun, BadInputFailsClearlyAndLeavesNoFile) {
  io::RunReader run(write_run("bad_run.h5", 0));
  const auto out = temp_dir() / "bad.mp4";
  auto expect_error = [&](MovieOptions o, const std::string& needle) {
    try {
      render_movie(run, o);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(o.output));
    EXPECT_FALSE(fs::exists(temp_path_for(o.output)));
  };
  auto o = small(out);
  o.overlay = "sigma";
  expect_error(o, "unknown overlay field 'sigma' (fields: count, vx, vy, phi");
  o = small(out);
  o.fields = {"vy", "pressure"};
  expect_error(o, "unknown field 'pressure'");
  o = small(out);
  o.t0 = 3.0;
  o.t1 = 1.0;
  expect_error(o, "empty time range");
  o = small(out);
  o.t0 = 100;
  expect_error(o, "empty time range");
  o = small(out);
  o.colormap = "jet";
  expect_error(o, "unknown colormap 'jet'");
  o = small(out);
  o.chains = true;  // this run stored no pair counts
  expect_error(o, "pair counts");
  o = small(out);
  o.color_range = std::pair{0.0, 10.0};
  o.color_scale = ColorScaleKind::Log;
  expect_error(o, "log colour scale needs a positive range");
  o = small(temp_dir() / "no-such-dir" / "m.mp4");
  expect_error(o, "does not exist");
  EXPECT_THROW(parse_codec("vp9"), Error);
  EXPECT_THROW(parse_layout("grid"), Error);
  EXPECT_THROW(parse_color_scale("sqrt"), Error);
}
