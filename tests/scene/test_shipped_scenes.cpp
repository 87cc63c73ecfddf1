// The scenes shipped in scenes/ parse, validate, and keep the promises the
// documents make about them (paper values; the demo's region inside its box).
#include <gtest/gtest.h>

#include <filesystem>

#include "scene/scene_parser.h"

namespace hopperflow {
namespace {

const std::filesystem::path kScenes = HOPPER_SCENES_DIR;

TEST(ShippedScenes, EveryTomlFileParses) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kScenes)) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(scene::parse_scene_file(entry.path(), {}));
    ++n;
  }
  EXPECT_GE(n, 2);
}

TEST(ShippedScenes, PaperSceneHasThePapersParameters) {
  const SceneDesc s = scene::parse_scene_file(kScenes / "paper.toml", {});
  EXPECT_EQ(s.n, 1000);
  EXPECT_DOUBLE_EQ(s.width, 20.0);
  EXPECT_DOUBLE_EQ(s.height, 76.5);
  EXPECT_DOUBLE_EQ(s.restitution, 0.8);
  EXPECT_DOUBLE_EQ(s.wall_tangential, 0.5);
  EXPECT_DOUBLE_EQ(s.reflect_probability, 0.5);
  EXPECT_DOUBLE_EQ(s.u_cut, 1e-3);
  EXPECT_DOUBLE_EQ(s.duration, 1000.0);
  EXPECT_DOUBLE_EQ(s.discard, 500.0);
  ASSERT_EQ(s.species.size(), 2u);
  EXPECT_DOUBLE_EQ(s.species[0].diameter, 1.0);
  EXPECT_DOUBLE_EQ(s.species[1].diameter, 1.2);
}

TEST(ShippedScenes, WideSceneIsThePaperSystemTwiceAsWide) {
  const SceneDesc p = scene::parse_scene_file(kScenes / "paper.toml", {});
  const SceneDesc w = scene::parse_scene_file(kScenes / "wide.toml", {});
  EXPECT_EQ(w.n, 2 * p.n);
  EXPECT_DOUBLE_EQ(w.width, 2 * p.width);
  EXPECT_DOUBLE_EQ(w.height, p.height);
  ASSERT_EQ(w.species.size(), p.species.size());
  for (std::size_t k = 0; k < p.species.size(); ++k) {
    EXPECT_DOUBLE_EQ(w.species[k].diameter, p.species[k].diameter);
    EXPECT_DOUBLE_EQ(w.species[k].fraction, p.species[k].fraction);
  }
  EXPECT_DOUBLE_EQ(w.opening, p.opening);
  EXPECT_DOUBLE_EQ(w.restitution, p.restitution);
  EXPECT_DOUBLE_EQ(w.wall_tangential, p.wall_tangential);
  EXPECT_DOUBLE_EQ(w.wall_normal, p.wall_normal);
  EXPECT_DOUBLE_EQ(w.reflect_probability, p.reflect_probability);
  EXPECT_DOUBLE_EQ(w.u_cut, p.u_cut);
  EXPECT_DOUBLE_EQ(w.duration, p.duration);
  EXPECT_DOUBLE_EQ(w.tau, p.tau);
  EXPECT_DOUBLE_EQ(w.discard, p.discard);
  EXPECT_DOUBLE_EQ(w.field_box, p.field_box);
  // The analysis region inside the dense column, which ends near y = 55.
  EXPECT_DOUBLE_EQ(w.region_y0, 10.0);
  EXPECT_DOUBLE_EQ(w.region_y1, 48.0);
}

TEST(ShippedScenes, DemoRegionLiesInsideItsBoxAndAfterItsTransient) {
  const SceneDesc s = scene::parse_scene_file(kScenes / "demo.toml", {});
  EXPECT_GT(s.region_y0, 0.0);
  EXPECT_LT(s.region_y1, s.height);
  EXPECT_LT(s.region_y0, s.region_y1);
  EXPECT_LT(s.discard, s.duration);
  EXPECT_LT(2 * s.wall_margin, s.width);
}

}  // namespace
}  // namespace hopperflow
