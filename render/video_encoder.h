#pragma once
// VideoEncoder — writes RGBA frames as a movie with libavcodec/libavformat (no
// external ffmpeg process; RGBA -> BT.709 limited-range YUV 4:2:0 by
// rgba_to_yuv420 (render/yuv.h), matching the stream's tags):
//   h264  libx264, yuv420p, tagged BT.709 (primaries, transfer, matrix, limited
//         range on the codec and the stream), MP4 with movflags=+faststart
//   mpeg4 MPEG-4 part 2, yuv420p, same tags and container
//   png   a directory of frame_000000.png, frame_000001.png, ...
// The output is written under a temporary name (`flow.tmp.mp4`, `frames.tmp/`)
// and renamed by finish(); if finish() is never reached (exception, error)
// the destructor removes the temporary, so a failed encode leaves nothing
// under the final name. finish() flushes the encoder (sends the end-of-stream
// frame and drains every packet), so no frame is lost.
//
//   render::VideoEncoder enc("flow.mp4", {.width = 1920, .height = 1080, .fps = 25});
//   for (...) enc.add_frame(image);     // Image of exactly width x height
//   enc.finish();
//
// AsyncVideoEncoder runs the colour conversion and encoding on a worker
// thread with a short queue, so rendering the next frame overlaps encoding.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "render/image.h"

namespace hopperflow::render {

enum class Codec { H264, MPEG4, PNG };
// "h264" | "mpeg4" | "png"; throws hopperflow::Error for anything else.
Codec parse_codec(std::string_view name);

struct VideoOptions {
  int width = 1920, height = 1080;  // must be even for h264/mpeg4
  int fps = 25;
  Codec codec = Codec::H264;
  int crf = 20;                      // h264 constant rate factor (0..51, lower = better); mpeg4: q = crf/6 (2..31)
  std::string preset = "ultrafast";  // x264 preset (docs/movies-and-figures.md, Speed, compares them)
  int threads = 0;                   // encoder threads (0 = codec default)
};

// Container metadata (mp4 tags such as "title", "comment"); ignored for png.
using VideoMetadata = std::vector<std::pair<std::string, std::string>>;

class VideoEncoder {
 public:
  // Opens the temporary output. Throws hopperflow::Error for odd sizes, a
  // missing codec, or an unwritable path.
  VideoEncoder(const std::filesystem::path& path, VideoOptions options, const VideoMetadata& metadata = {});
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  void add_frame(const Image& frame);
  // Flushes, closes and renames to the final path. Returns the number of frames written.
  std::int64_t finish();
  std::int64_t frames() const;
  const std::filesystem::path& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class AsyncVideoEncoder {
 public:
  AsyncVideoEncoder(const std::filesystem::path& path, VideoOptions options, const VideoMetadata& metadata = {},
                    std::size_t queue_depth = 3);
  ~AsyncVideoEncoder();  // stops the worker; the temporary is removed unless finish() succeeded
  // An image of the movie's size to draw into (recycled from encoded frames).
  Image acquire();
  // Queues a frame (blocks while the queue is full). Rethrows a worker error.
  void add_frame(Image frame);
  std::int64_t finish();

 private:
  void run();
  VideoEncoder encoder_;
  std::size_t depth_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Image> queue_;
  std::vector<Image> free_;
  bool closing_ = false;
  std::exception_ptr error_;
  std::thread worker_;
};

}  // namespace hopperflow::render
