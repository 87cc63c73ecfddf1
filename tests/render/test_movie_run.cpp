// `hopper render` end to end on a synthetic run file written with
// io::RunWriter: the movie has one frame per point of the time grid (decoded
// back), the automatic colour range is the 2nd–98th percentile of the known
// collision frequencies, a snapshot PNG carries scene and time, and bad
// input fails clearly without leaving a file under the output name.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "test_util.h"
#include "decode.h"
#include "io/run_writer.h"
#include "render/movie/movie.h"
#include "scene/scene_parser.h"

using namespace hopperflow;
using namespace hopperflow::render;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() { return hopperflow::testing::temp_dir("movie_test"); }

SceneDesc scene(int pairs_every) {
  return scene::parse_scene_text(
      "version = 1\nname = \"moviescene\"\n[particles]\nn = 40\n[box]\nwidth = 10\nheight = 20\n"
      "[hopper]\nopening = 3\n[run]\nduration = 4.0\ntau = 0.1\nseed = 3\n"
      "[output]\ntrajectory_every = 2\npairs_every = " + std::to_string(pairs_every) +
          "\n[analysis]\ndiscard = 1\nregion_y = [5, 15]\n",
      "moviescene.toml");
}

// Disk i collides (i % 20) times in every window: frequency (i % 20) / tau.
fs::path write_run(const std::string& name, int pairs_every) {
  const SceneDesc s = scene(pairs_every);
  const auto path = temp_dir() / name;
  std::vector<double> radius(40);
  std::vector<int> species(40);
  for (int i = 0; i < 40; ++i) radius[i] = i % 2 ? 0.6 : 0.5, species[i] = i % 2;
  io::RunWriter w(path, s, radius, species);
  const FieldGrid grid = FieldGrid::make(s.field_box, s.width, s.height);
  const int frames = 40;
  for (int k = 0; k < frames; ++k) {
    Frame f;
    f.index = k;
    f.tau = s.tau;
    f.time = k * s.tau;
    f.grid = grid;
    for (int i = 0; i < 40; ++i) {
      f.position.push_back({1.0 + 1.1 * (i % 8), 1.0 + 1.1 * (i / 8) + 0.01 * k});
      f.velocity.push_back({0, -0.1});
      f.collisions.push_back(static_cast<std::uint32_t>(i % 20));
    }
    for (std::uint32_t i = 0; i + 1 < 40; ++i) f.pairs.push_back({i, i + 1, 1 + i % 5});
    f.fields.resize(grid.size());
    for (int iy = 0; iy < grid.ny; ++iy)
      for (int ix = 0; ix < grid.nx; ++ix) {
        const auto b = grid.index(ix, iy);
        f.fields.count[b] = iy < 4 ? 3 : 0;
        f.fields.vy[b] = iy < 4 ? -0.2 * (ix + 1) : 0;
        f.fields.phi[b] = iy < 4 ? 0.8 : 0;
      }
    w.append(f);
  }
  io::RunStatus st;
  st.complete = true;
  st.frames = frames;
  st.sim_time = frames * s.tau;
  w.finish(st);
  return path;
}

MovieOptions small(const fs::path& out) {
  MovieOptions o;
  o.output = out;
  o.width = 320;
  o.height = 240;
  o.fps = 10;
  o.frames_per_time = 5;
  return o;
}

}  // namespace

TEST(MovieRun, OneFramePerGridPointWithTheKnownColourRange) {
  io::RunReader run(write_run("run.h5", 1));
  auto opt = small(temp_dir() / "movie.mp4");
  opt.overlay = "vy";
  opt.chains = true;
  opt.t0 = 0.4;
  opt.t1 = 3.4;  // grid 0.4, 0.6, ..., 3.4: 16 frames
  const MovieReport rep = render_movie(run, opt);
  EXPECT_EQ(rep.frames, 16);
  EXPECT_NE(rep.renderer.find("llvmpipe"), std::string::npos);
  // Frequencies (i % 20) / 0.1 over 40 disks; collision window = 1/5 = 2 windows, same mean.
  std::vector<double> f;
  for (int i = 0; i < 40; ++i) f.push_back((i % 20) / 0.1);
  std::sort(f.begin(), f.end());
  EXPECT_NEAR(rep.color_lo, f[static_cast<std::size_t>(std::floor(0.02 * 39 + 0.5))], 1e-9);
  EXPECT_NEAR(rep.color_hi, f[static_cast<std::size_t>(std::floor(0.98 * 39 + 0.5))], 1e-9);
  EXPECT_NEAR(rep.overlay_hi, -rep.overlay_lo, 1e-12);  // signed field: symmetric about 0
  EXPECT_GT(rep.overlay_hi, 0.5);
  const auto d = hopperflow::testing::decode(opt.output);
  EXPECT_EQ(d.frames.size(), 16u);
  EXPECT_NEAR(d.duration, 1.6, 0.15);
  EXPECT_EQ(d.frames[0].width, 320);
  EXPECT_FALSE(fs::exists(temp_path_for(opt.output)));
}

TEST(MovieRun, SnapshotPngCarriesSceneAndTime) {
  io::RunReader run(write_run("snap_run.h5", 1));
  auto opt = small(temp_dir() / "unused.mp4");
  opt.width = 301;  // rounded up to even
  const auto png = temp_dir() / "snap.png";
  render_snapshot(run, 2.05, png, opt);
  const PngFile p = read_png(png);
  EXPECT_EQ(p.image.width, 302);
  EXPECT_EQ(p.text.at("scene"), "moviescene");
  EXPECT_NEAR(std::stod(p.text.at("time")), 2.0, 1e-9);  // nearest trajectory frame (every 2nd: 0.2 apart)
  EXPECT_EQ(p.text.at("frame"), "20");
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
  expect_error(o, "unknown overlay field 'sigma'");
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
  o = small(temp_dir() / "no-such-dir" / "m.mp4");
  expect_error(o, "does not exist");
  EXPECT_THROW(parse_codec("vp9"), Error);
}
