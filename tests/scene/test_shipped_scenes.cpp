// The scenes shipped in scenes/ parse, validate, and keep the promises the
// README makes about them (paper values; the demo's region inside its box).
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
