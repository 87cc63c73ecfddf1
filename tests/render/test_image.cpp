// PNG round trip (pixels and tEXt metadata), atomic writes, clear errors.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "test_util.h"
#include "render/image.h"

using namespace hopperflow;
using namespace hopperflow::render;
namespace fs = std::filesystem;

namespace {
fs::path temp_dir() { return hopperflow::testing::temp_dir("render_test"); }
}  // namespace

TEST(Png, RoundTripPixelsAndText) {
  Image img(37, 21);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      img.at(x, y) = {static_cast<std::uint8_t>(7 * x), static_cast<std::uint8_t>(11 * y),
                      static_cast<std::uint8_t>(x ^ y), static_cast<std::uint8_t>(255 - x)};
  const auto path = temp_dir() / "round.png";
  write_png(path, img, {{"scene", "hopper A=6"}, {"time", "612.5"}});
  EXPECT_FALSE(fs::exists(temp_path_for(path)));
  const PngFile back = read_png(path);
  ASSERT_EQ(back.image.width, 37);
  ASSERT_EQ(back.image.height, 21);
  EXPECT_EQ(back.image.pixels, img.pixels);
  EXPECT_EQ(back.text.at("scene"), "hopper A=6");
  EXPECT_EQ(back.text.at("time"), "612.5");
  fs::remove(path);
}

TEST(Png, UnwritableAndMissingFilesAreClearErrors) {
  Image img(4, 4, {1, 2, 3, 255});
  try {
    write_png("/nonexistent-dir/x/out.png", img);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_png(temp_dir() / "missing.png"), Error);
  const auto bogus = temp_dir() / "bogus.png";
  { std::FILE* f = std::fopen(bogus.c_str(), "w"); std::fputs("not a png", f); std::fclose(f); }
  EXPECT_THROW(read_png(bogus), Error);
  EXPECT_THROW(write_png(temp_dir() / "empty.png", Image()), Error);
}

TEST(Png, FailedWriteLeavesNoFileUnderTheFinalName) {
  const auto path = temp_dir() / "atomic.bin";
  EXPECT_THROW(write_atomically(path, [](const fs::path& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    std::fputs("half", f);
    std::fclose(f);
    throw Error("boom");
  }), Error);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(temp_path_for(path)));
}
