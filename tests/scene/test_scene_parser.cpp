// Scene parsing: defaults, overrides, canonical text, and one test per error kind.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "scene/scene_parser.h"
#include "scene/scene_values.h"

using namespace hopperflow;
using scene::parse_scene_text;

namespace {

std::string error_of(std::string_view text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene_text(text, "x.toml", overrides);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_same_values(const SceneDesc& a, const SceneDesc& b) {
  auto va = scene::scene_values(a), vb = scene::scene_values(b);
  ASSERT_EQ(va.size(), vb.size());
  for (std::size_t k = 0; k < va.size(); ++k)
    EXPECT_TRUE(va[k].value == vb[k].value) << va[k].key << ": " << scene::to_toml_value(va[k].value) << " vs "
                                            << scene::to_toml_value(vb[k].value);
  EXPECT_EQ(a.wall_normal_given, b.wall_normal_given);
}

TEST(SceneParser, VersionOnlyGivesThePaperDefaults) {
  SceneDesc s = parse_scene_text("version = 1\n", "x.toml");
  EXPECT_EQ(s.n, 1000);
  ASSERT_EQ(s.species.size(), 2u);
  EXPECT_DOUBLE_EQ(s.species[0].diameter, 1.0);
  EXPECT_DOUBLE_EQ(s.species[1].diameter, 1.2);
  EXPECT_DOUBLE_EQ(s.species[0].fraction, 0.5);
  EXPECT_DOUBLE_EQ(s.width, 20.0);
  EXPECT_DOUBLE_EQ(s.height, 76.5);
  EXPECT_EQ(s.base, BaseKind::Hopper);
  EXPECT_DOUBLE_EQ(s.restitution, 0.8);
  EXPECT_DOUBLE_EQ(s.wall_tangential, 0.5);
  EXPECT_DOUBLE_EQ(s.wall_normal, 0.8);
  EXPECT_FALSE(s.wall_normal_given);
  EXPECT_DOUBLE_EQ(s.reflect_probability, 0.5);
  EXPECT_DOUBLE_EQ(s.u_cut, 1e-3);
  EXPECT_DOUBLE_EQ(s.duration, 1000.0);
  EXPECT_DOUBLE_EQ(s.discard, 500.0);
  EXPECT_DOUBLE_EQ(s.tau, 0.05);
  EXPECT_EQ(s.gravity, (Vec2{0, -1}));
  EXPECT_DOUBLE_EQ(s.region_y0, 35.0);
  EXPECT_DOUBLE_EQ(s.region_y1, 70.0);
  EXPECT_EQ(s.toml_text, "version = 1\n");
  EXPECT_EQ(s.source_path, "x.toml");
  expect_same_values(s, SceneDesc{});
}

TEST(SceneParser, ReadsEveryTable) {
  SceneDesc s = parse_scene_text(R"(version = 1
name = "mono"
gravity = [0.0, 0]
[particles]
n = 100
diameters = [1.0]
[box]
width = 30
height = 30
periodic_x = true
periodic_y = true
[hopper]
base = "closed"
reinsert_velocity = "zero"
[collisions]
restitution = 1.0
wall_tangential = 1
[init]
kind = "random"
temperature = 0.5
[run]
duration = 10
tau = 0.1
seed = 42
[output]
trajectory_every = 1
pairs_every = 0
[fields]
box = 3
[analysis]
discard = 2
region_y = [0, 30]
wall_margin = 0
)", "x.toml");
  EXPECT_EQ(s.name, "mono");
  EXPECT_EQ(s.gravity, (Vec2{0, 0}));
  ASSERT_EQ(s.species.size(), 1u);
  EXPECT_DOUBLE_EQ(s.species[0].fraction, 1.0);
  EXPECT_TRUE(s.periodic_x && s.periodic_y);
  EXPECT_EQ(s.base, BaseKind::Closed);
  EXPECT_EQ(s.reinsert_velocity, ReinsertVelocity::Zero);
  EXPECT_DOUBLE_EQ(s.wall_normal, 1.0);  // follows restitution when not given
  EXPECT_EQ(s.init, InitKind::Random);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.pairs_every, 0);
  EXPECT_DOUBLE_EQ(s.field_box, 3.0);
  EXPECT_DOUBLE_EQ(s.funnel_angle, 0.0);  // flat base unless asked
  EXPECT_DOUBLE_EQ(parse_scene_text("version = 1\n[hopper]\nfunnel_angle = 45\n", "x.toml").funnel_angle, 45.0);
}

// A box lower than 70 d cannot hold the paper's region [35, 70]: the default
// follows the box (the same fractions of H) instead of refusing the scene;
// a region the user writes is kept exactly, and a tall box keeps [35, 70].
// The same for the wall margin of a narrow box.
TEST(SceneParser, DefaultRegionFollowsASmallBox) {
  SceneDesc low = parse_scene_text("version = 1\n[particles]\nn = 1\n[box]\nwidth = 5\nheight = 10\n"
                                   "[hopper]\nbase = \"closed\"\n", "x.toml");
  EXPECT_DOUBLE_EQ(low.region_y0, 35.0 / 76.5 * 10.0);
  EXPECT_DOUBLE_EQ(low.region_y1, 70.0 / 76.5 * 10.0);
  SceneDesc tall = parse_scene_text("version = 1\n[box]\nheight = 90\n", "x.toml");
  EXPECT_DOUBLE_EQ(tall.region_y0, 35.0);
  EXPECT_DOUBLE_EQ(tall.region_y1, 70.0);
  SceneDesc given = parse_scene_text("version = 1\n[particles]\nn = 10\n[box]\nheight = 10\n"
                                     "[analysis]\nregion_y = [1, 9]\n", "x.toml");
  EXPECT_DOUBLE_EQ(given.region_y0, 1.0);
  EXPECT_DOUBLE_EQ(given.region_y1, 9.0);
  // Likewise the wall margin in a box narrower than two default margins; one the user writes is checked.
  SceneDesc thin = parse_scene_text("version = 1\n[particles]\nn = 5\n[box]\nwidth = 3\nheight = 20\n"
                                    "[hopper]\nbase = \"closed\"\n", "x.toml");
  EXPECT_DOUBLE_EQ(thin.wall_margin, 0.75);
  EXPECT_THROW(parse_scene_text("version = 1\n[particles]\nn = 5\n[box]\nwidth = 3\nheight = 20\n"
                                "[hopper]\nbase = \"closed\"\n[analysis]\nwall_margin = 2\n", "x.toml"),
               hopperflow::Error);
}

TEST(SceneParser, FractionsAreNormalised) {
  SceneDesc s = parse_scene_text("version = 1\n[particles]\ndiameters = [1, 1.2, 1.4]\nfractions = [1, 1, 2]\n", "x");
  ASSERT_EQ(s.species.size(), 3u);
  EXPECT_DOUBLE_EQ(s.species[2].fraction, 0.5);
  EXPECT_DOUBLE_EQ(s.species[0].fraction + s.species[1].fraction + s.species[2].fraction, 1.0);
}

TEST(SceneParser, OverridesApplyBeforeValidationAndAreRecorded) {
  std::string text = "version = 1\n[hopper]\nopening = 6\n";
  SceneDesc s = parse_scene_text(text, "x.toml",
                                 {"hopper.opening=4.5", "run.seed=7", "hopper.base=closed", "fields.box = 4",
                                  "name=\"sweep A4.5\"", "gravity=[0, -2]"});
  EXPECT_DOUBLE_EQ(s.opening, 4.5);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.base, BaseKind::Closed);  // a bare word is taken as a string
  EXPECT_DOUBLE_EQ(s.field_box, 4.0);
  EXPECT_EQ(s.name, "sweep A4.5");
  EXPECT_EQ(s.gravity, (Vec2{0, -2}));
  EXPECT_NE(s.toml_text.find("--set hopper.opening=4.5"), std::string::npos);
  // The stored text reproduces the scene.
  expect_same_values(parse_scene_text(s.toml_text, "stored"), s);

  // An override can make an impossible file valid (applied before validation) ...
  EXPECT_NO_THROW(parse_scene_text("version = 1\n[hopper]\nopening = 30\n", "x", {"hopper.opening=5"}));
  // ... and an override's error names the --set.
  EXPECT_EQ(error_of(text, {"hopper.opening=25"}),
            "x.toml (--set hopper.opening): hopper.opening = 25 must be less than box.width = 20 (default) for a hopper base");
  EXPECT_EQ(error_of(text, {"hopper.openin=3"}),
            "x.toml (--set hopper.openin): unknown key 'hopper.openin' (did you mean 'hopper.opening'?)");
  EXPECT_NE(error_of(text, {"opening"}).find("must look like key=value"), std::string::npos);
  EXPECT_NE(error_of(text, {"hopper.opening.x=1"}).find("'hopper.opening' is not a table"), std::string::npos);
}

TEST(SceneParser, CanonicalTextRoundTrips) {
  SceneDesc s;
  s.name = "code \"quoted\"";
  s.opening = (0.1 + 0.2) * 10;  // 3.0000000000000004: needs all 17 digits
  s.n = 500;
  s.species = {{1.0, 0.25}, {1.4, 0.75}};
  s.wall_normal = 0.3;
  s.wall_normal_given = true;
  s.seed = 123456789012345ull;
  s.region_y0 = 30;
  expect_same_values(parse_scene_text(scene::scene_to_toml(s), "canon"), s);
  SceneDesc d;  // without wall_normal the text must let it follow restitution
  d.restitution = 0.9;
  d.wall_normal = 0.9;
  SceneDesc back = parse_scene_text(scene::scene_to_toml(d), "canon");
  EXPECT_FALSE(back.wall_normal_given);
  EXPECT_DOUBLE_EQ(back.wall_normal, 0.9);
}

TEST(SceneParser, ReadsFilesAndNamesMissingOnes) {
  auto p = std::filesystem::temp_directory_path() / ("hopper-scene-test-" + std::to_string(::getpid()) + ".toml");
  { std::ofstream(p) << "version = 1\n[box]\nwidth = -3\n"; }
  try {
    scene::parse_scene_file(p);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ":3: box.width = -3 must be > 0");
  }
  std::filesystem::remove(p);
  EXPECT_THROW(scene::parse_scene_file("/nonexistent/scene.toml"), Error);
}

struct ErrorCase {
  const char* what;
  const char* text;
  const char* expected;  // exact message for "x.toml"
};

class SceneErrors : public ::testing::TestWithParam<ErrorCase> {};

// Exact messages (the syntax case checks toml++'s prefix "file:line:column").
TEST_P(SceneErrors, NameFileLineAndKey) {
  std::string err = error_of(GetParam().text);
  EXPECT_TRUE(err.starts_with(GetParam().expected)) << err;
  std::string_view want = GetParam().expected;
  EXPECT_TRUE(want.ends_with(": ") || err.size() == want.size()) << err;
}

INSTANTIATE_TEST_SUITE_P(
    EveryKind, SceneErrors,
    ::testing::Values(
        ErrorCase{"syntax", "version = 1\n[box]\nwidth = = 3\n", "x.toml:3:9: TOML syntax error: "},
        ErrorCase{"unknown key", "version = 1\n[hopper]\nopenng = 4\n",
                  "x.toml:3: unknown key 'hopper.openng' (did you mean 'hopper.opening'?)"},
        ErrorCase{"unknown key, other table", "version = 1\n[run]\nopening = 4\n",
                  "x.toml:3: unknown key 'run.opening' (did you mean 'hopper.opening'?)"},
        ErrorCase{"unknown table", "version = 1\n[hoper]\nopening = 4\n",
                  "x.toml:2: unknown key 'hoper' (did you mean [hopper]?)"},
        ErrorCase{"no suggestion when nothing is close", "version = 1\n[zzzzzzzz]\nq = 4\n",
                  "x.toml:2: unknown key 'zzzzzzzz'"},
        ErrorCase{"table key at top level", "version = 1\nopening = 4\n",
                  "x.toml:2: unknown key 'opening' (did you mean 'hopper.opening'?)"},
        ErrorCase{"top-level key after a table", "version = 1\n[run]\nseed = 2\ngravity = [0, 0]\n",
                  "x.toml:4: unknown key 'run.gravity' (did you mean 'gravity'? top-level keys must come before the "
                  "first [table])"},
        ErrorCase{"wrong type", "version = 1\n[hopper]\nopening = \"wide\"\n", "x.toml:3: hopper.opening must be a number"},
        ErrorCase{"wrong type int", "version = 1\n[particles]\nn = 10.5\n", "x.toml:3: particles.n must be an integer"},
        ErrorCase{"wrong type bool", "version = 1\n[box]\nlid = 1\n", "x.toml:3: box.lid must be true or false"},
        ErrorCase{"table for value", "version = 1\n[hopper.opening]\nx = 1\n",
                  "x.toml:2: hopper.opening must be a number, not a table"},
        ErrorCase{"version missing", "[box]\nwidth = 10\n",
                  "x.toml: missing 'version = 1' (top-level key, before any [table])"},
        ErrorCase{"version unsupported", "version = 2\n",
                  "x.toml:1: version = 2 is not supported (this hopperflow reads version 1)"},
        ErrorCase{"bad choice", "version = 1\n[hopper]\nbase = \"funnel\"\n",
                  "x.toml:3: hopper.base = \"funnel\" must be one of \"hopper\", \"closed\""},
        ErrorCase{"negative size", "version = 1\n[box]\nwidth = -20\n", "x.toml:3: box.width = -20 must be > 0"},
        ErrorCase{"zero size", "version = 1\n[box]\nheight = 0\n", "x.toml:3: box.height = 0 must be > 0"},
        ErrorCase{"opening too wide", "version = 1\n[box]\nwidth = 10\n[hopper]\nopening = 10\n",
                  "x.toml:5: hopper.opening = 10 must be less than box.width = 10 for a hopper base"},
        ErrorCase{"opening not positive", "version = 1\n[hopper]\nopening = 0\n",
                  "x.toml:3: hopper.opening = 0 must be > 0 for a hopper base (use hopper.base = \"closed\" for no outlet)"},
        ErrorCase{"fractions sum to zero", "version = 1\n[particles]\ndiameters = [1, 2]\nfractions = [0, 0]\n",
                  "x.toml:4: particles.fractions must sum to more than 0"},
        ErrorCase{"fractions length", "version = 1\n[particles]\ndiameters = [1, 2]\nfractions = [1]\n",
                  "x.toml:4: particles.fractions has 1 entries but particles.diameters has 2"},
        ErrorCase{"restitution above 1", "version = 1\n[collisions]\nrestitution = 1.5\n",
                  "x.toml:3: collisions.restitution = 1.5 must be in [0, 1]"},
        ErrorCase{"wall restitution below 0", "version = 1\n[collisions]\nwall_normal = -0.1\n",
                  "x.toml:3: collisions.wall_normal = -0.1 must be in [0, 1]"},
        ErrorCase{"too many disks", "version = 1\n[particles]\nn = 2000\n",
                  "x.toml:3: particles.n = 2000 disks do not fit: they cover 1.25 of the 20 x 76.5 box (at most 0.85 "
                  "is possible)"},
        ErrorCase{"disk wider than box", "version = 1\n[particles]\nn = 1\n[box]\nwidth = 1.1\n[hopper]\nopening = 0.5\n",
                  "x.toml:5: box.width = 1.1 must be larger than the largest disk diameter 1.2"},
        ErrorCase{"tau zero", "version = 1\n[run]\ntau = 0\n", "x.toml:3: run.tau = 0 must be > 0"},
        ErrorCase{"duration below tau", "version = 1\n[run]\nduration = 0.01\n",
                  "x.toml:3: run.duration = 0.01 must be at least run.tau = 0.05 (default) (at least one frame)"},
        ErrorCase{"periodic y with hopper", "version = 1\n[box]\nperiodic_y = true\n",
                  "x.toml:3: box.periodic_y = true needs hopper.base = \"closed\" (a periodic y has no base or outlet)"},
        ErrorCase{"region outside box", "version = 1\n[analysis]\nregion_y = [35, 80]\n",
                  "x.toml:3: analysis.region_y = [35, 80] must satisfy 0 <= y0 < y1 <= box.height = 76.5 (default)"},
        ErrorCase{"region needs two numbers", "version = 1\n[analysis]\nregion_y = [35]\n",
                  "x.toml:3: analysis.region_y must be [y0, y1] (2 numbers), got 1"},
        ErrorCase{"trajectory_every below 1", "version = 1\n[output]\ntrajectory_every = 0\n",
                  "x.toml:3: output.trajectory_every = 0 must be >= 1"},
        ErrorCase{"field box zero", "version = 1\n[fields]\nbox = 0\n",
                  "x.toml:3: fields.box = 0 must be > 0 and at most the box size (20 x 76.5)"},
        ErrorCase{"field box larger than box", "version = 1\n[fields]\nbox = 21\n",
                  "x.toml:3: fields.box = 21 must be > 0 and at most the box size (20 x 76.5)"},
        ErrorCase{"negative seed", "version = 1\n[run]\nseed = -1\n", "x.toml:3: run.seed = -1 must be >= 0"},
        ErrorCase{"negative clog stop", "version = 1\n[run]\nstop_when_clogged = -2\n",
                  "x.toml:3: run.stop_when_clogged = -2 must be >= 0 (0 = never stop a clogged hopper)"},
        ErrorCase{"neighbour box too large", "version = 1\n[run]\nneighbour_box = 0.5\n",
                  "x.toml:3: run.neighbour_box = 0.5 must be in [0.01, 0.45] (smallest diameters; smaller boxes rebuild the neighbour lists almost every event)"},
        ErrorCase{"zero neighbour box", "version = 1\n[run]\nneighbour_box = 0\n",
                  "x.toml:3: run.neighbour_box = 0 must be in [0.01, 0.45] (smallest diameters; smaller boxes rebuild the neighbour lists almost every event)"},
        ErrorCase{"funnel angle of 90", "version = 1\n[hopper]\nfunnel_angle = 90\n",
                  "x.toml:3: hopper.funnel_angle = 90 must be in [0, 90) degrees (0 = flat base)"},
        ErrorCase{"negative funnel angle", "version = 1\n[hopper]\nfunnel_angle = -10\n",
                  "x.toml:3: hopper.funnel_angle = -10 must be in [0, 90) degrees (0 = flat base)"},
        ErrorCase{"funnel on a closed base", "version = 1\n[hopper]\nbase = \"closed\"\nfunnel_angle = 30\n",
                  "x.toml:4: hopper.funnel_angle = 30 needs hopper.base = \"hopper\" (the funnel walls end at the "
                  "outlet)"},
        ErrorCase{"funnel without side walls", "version = 1\n[box]\nperiodic_x = true\n[hopper]\nfunnel_angle = 30\n",
                  "x.toml:5: hopper.funnel_angle = 30 needs side walls (box.periodic_x = false): the funnel walls end "
                  "at them"},
        ErrorCase{"funnel too tall", "version = 1\n[hopper]\nfunnel_angle = 85\n",
                  "x.toml:3: hopper.funnel_angle = 85 makes funnel walls 80.01 high ((W - A)/2 tan θ), more than "
                  "half of box.height = 76.5 (default)"},
        ErrorCase{"wall margin too wide", "version = 1\n[analysis]\nwall_margin = 10\n",
                  "x.toml:3: analysis.wall_margin = 10 must be >= 0 and leave part of box.width = 20 (default) (2 "
                  "margins < width)"}),
    [](const auto& test) {
      std::string name = test.param.what;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

}  // namespace
