// A quick bounded mutation test of the scene parser (the libFuzzer target in
// fuzz/ does the long version): mutated shipped scenes either parse into a
// valid scene or are refused with hopperflow::Error, never anything else.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/error.h"
#include "scene/scene_check.h"
#include "scene/scene_parser.h"

using namespace hopperflow;

TEST(SceneMutations, MutatedScenesAreParsedOrRefusedWithAnError) {
  std::vector<std::string> seeds;
  for (const auto& e : std::filesystem::directory_iterator(HOPPER_SCENES_DIR))
    if (e.path().extension() == ".toml") {
      std::ifstream in(e.path());
      std::ostringstream text;
      text << in.rdbuf();
      seeds.push_back(text.str());
    }
  ASSERT_FALSE(seeds.empty());
  const std::string alphabet = "0123456789.-+e=[]\"#\n ,abcxyz_";
  std::mt19937_64 rng(2026);
  int parsed = 0, refused = 0;
  for (int k = 0; k < 3000; ++k) {
    std::string text = seeds[rng() % seeds.size()];
    for (int m = 0, count = 1 + static_cast<int>(rng() % 4); m < count && !text.empty(); ++m) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[at] = alphabet[rng() % alphabet.size()]; break;
        case 1: text.erase(at, 1 + rng() % 8); break;
        default: text.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
      }
    }
    try {
      const SceneDesc s = scene::parse_scene_text(text, "mutated.toml");
      scene::validate(s);
      ++parsed;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("mutated.toml", 0), 0u) << e.what();
      ++refused;
    }
  }
  EXPECT_GT(parsed, 100);
  EXPECT_GT(refused, 100);
}
