// Scene values checked for sense: each value that would grind, mislead or
// exhaust memory is refused at once, naming its key and the bound.
#include <gtest/gtest.h>

#include <chrono>

#include "core/error.h"
#include "core/field_grid.h"
#include "scene/scene_check.h"
#include "scene/scene_parser.h"

using namespace hopperflow;

namespace {

struct BadValue {
  std::vector<std::string> sets;  // --set overrides of the default scene
  std::string key;                // the key the message must name
  std::string bound;              // a piece of the bound it must state
};

TEST(SceneBounds, EachBadValueIsRefusedWithinASecondNamingItsKey) {
  const std::vector<BadValue> table = {
      {{"box.height=1e7"}, "box.height", "at most 100000"},
      {{"box.height=2147483648"}, "box.height", "at most"},
      {{"box.width=1e308"}, "box.width", "at most"},
      {{"box.height=1e30"}, "box.height", "float32"},
      {{"fields.box=1e-6"}, "fields.box", "at least 0.1"},
      {{"fields.box=1e-3"}, "fields.box", "at least"},
      {{"fields.box=1e-300"}, "fields.box", "at least"},
      {{"run.neighbour_box=1e-9"}, "run.neighbour_box", "[0.01, 0.45]"},
      {{"hopper.opening=0.5"}, "hopper.opening", "wider than the smallest disk"},
      {{"collisions.u_cut=1e8"}, "collisions.u_cut", "speed scale"},
      {{"run.tau=1e-300", "run.duration=0.05"}, "run.tau", "frames"},
      {{"run.tau=1", "run.duration=0.5"}, "run.duration", "at least"},
      {{"box.periodic_x=true", "hopper.base=\"closed\"", "box.width=3"}, "box.width", "periodic box"},
      {{"particles.n=300000000", "box.width=30000", "box.height=30000", "hopper.base=\"closed\""}, "particles.n", "at most"},
      {{"run.duration=1e300"}, "run.duration", "frames"},
      {{"particles.diameters=[1e-9, 1.0]"}, "box.width", "at most"},
  };
  for (const auto& row : table) {
    const auto t0 = std::chrono::steady_clock::now();
    std::string err = "(no error)";
    try {
      scene::parse_scene_text("version = 1\n", "bad.toml", row.sets);
    } catch (const Error& e) {
      err = e.what();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(seconds, 1.0) << row.sets[0];
    EXPECT_EQ(err.rfind("bad.toml", 0), 0u) << row.sets[0] << ": " << err;
    EXPECT_NE(err.find(row.key + " ="), std::string::npos) << row.sets[0] << ": " << err;
    EXPECT_NE(err.find(row.bound), std::string::npos) << row.sets[0] << ": " << err;
  }
}

// The engine applies the same rules to a scene built in code.
TEST(SceneBounds, ValidateNamesTheKeyOfASceneBuiltInCode) {
  SceneDesc s;
  s.field_box = 1e-300;
  try {
    scene::validate(s);
    FAIL() << "fields.box = 1e-300 accepted";
  } catch (const scene::SceneError& e) {
    EXPECT_EQ(e.key(), "fields.box");
  }
  EXPECT_NO_THROW(scene::validate(SceneDesc{}));
}

// A scene beyond the machine's memory is refused before anything is
// allocated, with the estimate; the default scene needs a few MB.
TEST(SceneBounds, MemoryEstimateRefusesScenesBeyondTheMachine) {
  SceneDesc big = scene::parse_scene_text(
      "version = 1\n[particles]\nn = 10000000\n[box]\nwidth = 4000\nheight = 4000\n[hopper]\nbase = \"closed\"\n",
      "big.toml");
  EXPECT_GT(big.n, 0);
  const auto m = scene::memory_estimate(big);
  EXPECT_GT(m.total(), 5e9);
  EXPECT_LT(m.total(), 5e10);
  try {
    scene::check_memory(big, 4e9);
    FAIL() << "10^7 disks accepted in 4 GB";
  } catch (const scene::SceneError& e) {
    EXPECT_EQ(e.key(), "particles.n");
    EXPECT_NE(std::string(e.what()).find("GB of memory"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("more than this machine's 4 GB"), std::string::npos) << e.what();
  }
  EXPECT_LT(scene::memory_estimate(SceneDesc{}).total(), 1e8);
  EXPECT_NO_THROW(scene::check_memory(SceneDesc{}, 1e9));
}

TEST(SceneBounds, FieldGridNeverWrapsAnOversizedCount) {
  EXPECT_THROW(FieldGrid::make(1e-300, 20, 76.5), Error);
  EXPECT_THROW(FieldGrid::make(0.0, 20, 76.5), Error);
  EXPECT_EQ(FieldGrid::make(2.0, 20, 76.5).ny, 39);
}

}  // namespace
