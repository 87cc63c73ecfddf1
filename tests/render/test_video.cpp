// Movies decoded back with libavformat/libavcodec: every frame arrives
// (frame count, duration), colours survive the BT.709 round trip (PSNR), the
// stream is tagged BT.709, and failures leave no file under the final name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "test_util.h"
#include "decode.h"
#include "render/draw.h"
#include "render/video_encoder.h"

using namespace hopperflow;
using namespace hopperflow::render;
using hopperflow::testing::decode;
using hopperflow::testing::Decoded;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() { return hopperflow::testing::temp_dir("video_test"); }

double psnr(const Image& a, const Image& b) {
  double se = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    if (i % 4 == 3) continue;
    const double d = static_cast<double>(a.pixels[i]) - b.pixels[i];
    se += d * d;
    ++n;
  }
  const double mse = se / n;
  return mse == 0 ? 99.0 : 10 * std::log10(255.0 * 255.0 / mse);
}

// Frames with moving antialiased disks and smooth colours, like the movie.
std::vector<Image> test_frames(int w, int h, int n) {
  GlContext gl(w, h);
  Canvas c(gl);
  std::vector<Image> frames;
  for (int k = 0; k < n; ++k) {
    c.clear({0.95f, 0.95f, 0.95f, 1});
    for (int i = 0; i < 12; ++i)
      c.circle({20.0 + 25 * i + 3 * k, 60.0 + 20 * std::sin(0.3 * k + i)}, 11,
               {0.1f + 0.07f * i, 0.3f, 0.9f - 0.06f * i, 1});
    c.rect({0, h - 30.0}, {w * (k + 1.0) / n, double(h)}, {0.8f, 0.2f, 0.1f, 1});
    frames.push_back(c.read());
  }
  return frames;
}

}  // namespace

class VideoCodecs : public ::testing::TestWithParam<Codec> {};

TEST_P(VideoCodecs, EveryFrameArrivesWithHighPsnr) {
  const int n = 37, fps = 25;  // odd count: nothing may be lost in the encoder's delay
  const auto frames = test_frames(320, 180, n);
  const auto path = temp_dir() / (GetParam() == Codec::H264 ? "h264.mp4" : "mpeg4.mp4");
  {
    AsyncVideoEncoder enc(path, {.width = 320, .height = 180, .fps = fps, .codec = GetParam(), .crf = 18});
    for (const auto& f : frames) enc.add_frame(f);
    EXPECT_EQ(enc.finish(), n);
  }
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(temp_path_for(path)));
  const Decoded d = decode(path);
  EXPECT_EQ(d.codec, GetParam() == Codec::H264 ? "h264" : "mpeg4");
  ASSERT_EQ(d.frames.size(), static_cast<std::size_t>(n));
  EXPECT_NEAR(d.duration, static_cast<double>(n) / fps, 1.5 / fps);
  EXPECT_EQ(d.primaries, AVCOL_PRI_BT709);
  EXPECT_EQ(d.colorspace, AVCOL_SPC_BT709);
  EXPECT_EQ(d.trc, AVCOL_TRC_BT709);
  EXPECT_EQ(d.range, AVCOL_RANGE_MPEG);
  double worst = 1e9;
  for (int k = 0; k < n; ++k) worst = std::min(worst, psnr(frames[k], d.frames[k]));
  EXPECT_GE(worst, 30.0);
  RecordProperty("worst_psnr_db", std::to_string(worst));
  std::printf("worst PSNR %.1f dB\n", worst);
  fs::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Movie, VideoCodecs, ::testing::Values(Codec::H264, Codec::MPEG4));

TEST(Video, PngSequenceIsADirectoryOfExactFrames) {
  const auto frames = test_frames(64, 48, 5);
  const auto dir = temp_dir() / "seq";
  VideoEncoder enc(dir, {.width = 64, .height = 48, .fps = 10, .codec = Codec::PNG});
  for (const auto& f : frames) enc.add_frame(f);
  EXPECT_FALSE(fs::exists(dir));  // only the temporary exists before finish()
  enc.finish();
  ASSERT_TRUE(fs::is_directory(dir));
  for (int k = 0; k < 5; ++k) {
    const auto back = read_png(dir / ("frame_00000" + std::to_string(k) + ".png"));
    EXPECT_EQ(back.image.pixels, frames[k].pixels);
  }
  // A second sequence replaces the first; a directory with other files is never replaced.
  {
    VideoEncoder again(dir, {.width = 64, .height = 48, .fps = 10, .codec = Codec::PNG});
    again.add_frame(frames[0]);
    again.finish();
  }
  EXPECT_FALSE(fs::exists(dir / "frame_000001.png"));
  { std::FILE* f = std::fopen((dir / "notes.txt").c_str(), "w"); std::fclose(f); }
  {
    VideoEncoder refuse(dir, {.width = 64, .height = 48, .fps = 10, .codec = Codec::PNG});
    refuse.add_frame(frames[0]);
    EXPECT_THROW(refuse.finish(), Error);
  }
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_FALSE(fs::exists(temp_path_for(dir)));
  fs::remove_all(dir);
}

TEST(Video, FailuresLeaveNothingUnderTheFinalName) {
  const auto path = temp_dir() / "broken.mp4";
  {
    VideoEncoder enc(path, {.width = 64, .height = 48, .fps = 25});
    enc.add_frame(Image(64, 48, {10, 20, 30, 255}));
    EXPECT_THROW(enc.add_frame(Image(32, 32)), Error);  // wrong size
    EXPECT_TRUE(fs::exists(temp_path_for(path)));
  }  // destroyed without finish(): the temporary goes
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(temp_path_for(path)));
  EXPECT_THROW(VideoEncoder(path, {.width = 63, .height = 48}), Error);           // odd size
  EXPECT_THROW(VideoEncoder("/nonexistent-dir/m.mp4", {.width = 64, .height = 48}), Error);
  EXPECT_THROW(parse_codec("h265"), Error);
  EXPECT_EQ(parse_codec("mpeg4"), Codec::MPEG4);
  VideoEncoder empty(path, {.width = 64, .height = 48});
  EXPECT_THROW(empty.finish(), Error);  // no frames
}
