#include "render/video_encoder.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
}

#include <algorithm>
#include <fmt/core.h>

#include "core/error.h"
#include "render/yuv.h"

namespace hopperflow::render {

Codec parse_codec(std::string_view name) {
  if (name == "h264") return Codec::H264;
  if (name == "mpeg4") return Codec::MPEG4;
  if (name == "png") return Codec::PNG;
  throw Error(fmt::format("unknown codec '{}' (known: h264, mpeg4, png)", name));
}

namespace {

std::string av_error(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

}  // namespace

struct VideoEncoder::Impl {
  std::filesystem::path path, tmp;
  VideoOptions opt;
  std::int64_t frames = 0;
  bool finished = false;
  // FFmpeg state (h264/mpeg4)
  AVFormatContext* fmt = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;

  [[noreturn]] void fail(const std::string& what, int code = 0) const {
    throw Error(code ? fmt::format("{}: {}: {}", path.string(), what, av_error(code))
                     : fmt::format("{}: {}", path.string(), what));
  }

  void open_ffmpeg(const VideoMetadata& metadata) {
    av_log_set_level(AV_LOG_ERROR);  // x264's banner and muxer notes are not for the user
    int rc = avformat_alloc_output_context2(&fmt, nullptr, "mp4", tmp.c_str());
    if (rc < 0 || !fmt) fail("cannot create MP4 container", rc);
    const AVCodec* enc = opt.codec == Codec::H264 ? avcodec_find_encoder_by_name("libx264")
                                                   : avcodec_find_encoder(AV_CODEC_ID_MPEG4);
    if (!enc) fail(opt.codec == Codec::H264 ? "libavcodec has no libx264 encoder" : "libavcodec has no MPEG-4 encoder");
    stream = avformat_new_stream(fmt, nullptr);
    codec = avcodec_alloc_context3(enc);
    if (!stream || !codec) fail("out of memory");
    codec->width = opt.width;
    codec->height = opt.height;
    codec->time_base = AVRational{1, opt.fps};
    codec->framerate = AVRational{opt.fps, 1};
    codec->pix_fmt = AV_PIX_FMT_YUV420P;
    codec->gop_size = 2 * opt.fps;
    codec->color_primaries = AVCOL_PRI_BT709;
    codec->color_trc = AVCOL_TRC_BT709;
    codec->colorspace = AVCOL_SPC_BT709;
    codec->color_range = AVCOL_RANGE_MPEG;
    codec->chroma_sample_location = AVCHROMA_LOC_LEFT;  // as rgba_to_yuv420 filters
    codec->thread_count = opt.threads;
    if (fmt->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* copts = nullptr;
    if (opt.codec == Codec::H264) {
      av_dict_set(&copts, "preset", opt.preset.c_str(), 0);
      av_dict_set(&copts, "crf", std::to_string(std::clamp(opt.crf, 0, 51)).c_str(), 0);
    } else {
      codec->flags |= AV_CODEC_FLAG_QSCALE;
      codec->global_quality = FF_QP2LAMBDA * std::clamp(opt.crf / 6, 2, 31);
      codec->max_b_frames = 0;
    }
    rc = avcodec_open2(codec, enc, &copts);
    av_dict_free(&copts);
    if (rc < 0) fail("cannot open the encoder", rc);
    rc = avcodec_parameters_from_context(stream->codecpar, codec);
    if (rc < 0) fail("cannot set stream parameters", rc);
    stream->time_base = codec->time_base;
    stream->avg_frame_rate = codec->framerate;
    for (const auto& [key, value] : metadata) av_dict_set(&fmt->metadata, key.c_str(), value.c_str(), 0);
    rc = avio_open(&fmt->pb, tmp.c_str(), AVIO_FLAG_WRITE);
    if (rc < 0) fail(fmt::format("cannot open '{}' for writing", tmp.string()), rc);
    AVDictionary* fopts = nullptr;
    av_dict_set(&fopts, "movflags", "+faststart", 0);
    rc = avformat_write_header(fmt, &fopts);
    av_dict_free(&fopts);
    if (rc < 0) fail("cannot write the MP4 header", rc);
    frame = av_frame_alloc();
    packet = av_packet_alloc();
    if (!frame || !packet) fail("out of memory");
    frame->format = codec->pix_fmt;
    frame->width = opt.width;
    frame->height = opt.height;
    frame->color_primaries = AVCOL_PRI_BT709;
    frame->color_trc = AVCOL_TRC_BT709;
    frame->colorspace = AVCOL_SPC_BT709;
    frame->color_range = AVCOL_RANGE_MPEG;
    rc = av_frame_get_buffer(frame, 0);
    if (rc < 0) fail("cannot allocate a frame", rc);
  }

  void drain(bool flushing) {
    for (;;) {
      int rc = avcodec_receive_packet(codec, packet);
      if (rc == AVERROR(EAGAIN) && !flushing) return;
      if (rc == AVERROR_EOF) return;
      if (rc < 0) fail("encoding failed", rc);
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_interleaved_write_frame(fmt, packet);
      if (rc < 0) fail("writing a packet failed", rc);
    }
  }

  void close_ffmpeg() {
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    if (fmt) {
      if (fmt->pb) avio_closep(&fmt->pb);
      avformat_free_context(fmt);
      fmt = nullptr;
    }
  }
};

VideoEncoder::VideoEncoder(const std::filesystem::path& path, VideoOptions options, const VideoMetadata& metadata)
    : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  m.path = path;
  m.opt = std::move(options);
  if (m.opt.width <= 0 || m.opt.height <= 0) m.fail(fmt::format("movie size {}x{} is not positive", m.opt.width, m.opt.height));
  if (m.opt.codec != Codec::PNG && (m.opt.width % 2 || m.opt.height % 2))
    m.fail(fmt::format("movie size {}x{} must be even for yuv420p", m.opt.width, m.opt.height));
  if (m.opt.fps <= 0 || m.opt.fps > 1000) m.fail(fmt::format("fps {} is not in 1..1000", m.opt.fps));
  check_writable_parent(path);
  m.tmp = temp_path_for(path);
  std::error_code ec;
  std::filesystem::remove_all(m.tmp, ec);  // a leftover from a killed run
  try {
    if (m.opt.codec == Codec::PNG) {
      if (!std::filesystem::create_directory(m.tmp, ec)) m.fail(fmt::format("cannot create directory '{}'", m.tmp.string()));
    } else {
      m.open_ffmpeg(metadata);
    }
  } catch (...) {
    m.close_ffmpeg();
    std::filesystem::remove_all(m.tmp, ec);
    throw;
  }
}

VideoEncoder::~VideoEncoder() {
  if (!impl_) return;
  impl_->close_ffmpeg();
  if (!impl_->finished) {
    std::error_code ec;
    std::filesystem::remove_all(impl_->tmp, ec);
  }
}

std::int64_t VideoEncoder::frames() const { return impl_->frames; }
const std::filesystem::path& VideoEncoder::path() const { return impl_->path; }

void VideoEncoder::add_frame(const Image& image) {
  auto& m = *impl_;
  if (m.finished) m.fail("frame added after finish()");
  if (image.width != m.opt.width || image.height != m.opt.height)
    m.fail(fmt::format("frame is {}x{}, the movie is {}x{}", image.width, image.height, m.opt.width, m.opt.height));
  if (m.opt.codec == Codec::PNG) {
    write_png(m.tmp / fmt::format("frame_{:06d}.png", m.frames), image, {}, 1);
    ++m.frames;
    return;
  }
  int rc = av_frame_make_writable(m.frame);
  if (rc < 0) m.fail("frame buffer not writable", rc);
  rgba_to_yuv420(image.pixels.data(), 4 * static_cast<std::ptrdiff_t>(image.width), image.width, image.height,
                 {m.frame->data[0], m.frame->data[1], m.frame->data[2]},
                 {m.frame->linesize[0], m.frame->linesize[1], m.frame->linesize[2]});
  m.frame->pts = m.frames++;
  rc = avcodec_send_frame(m.codec, m.frame);
  if (rc < 0) m.fail("encoder refused a frame", rc);
  m.drain(false);
}

std::int64_t VideoEncoder::finish() {
  auto& m = *impl_;
  if (m.finished) return m.frames;
  if (m.frames == 0) m.fail("no frames to write");
  if (m.opt.codec != Codec::PNG) {
    int rc = avcodec_send_frame(m.codec, nullptr);  // end of stream: the encoder hands out what it holds
    if (rc < 0) m.fail("cannot flush the encoder", rc);
    m.drain(true);
    rc = av_write_trailer(m.fmt);
    if (rc < 0) m.fail("cannot finish the MP4 file", rc);
    m.close_ffmpeg();
    std::filesystem::rename(m.tmp, m.path);
  } else {
    std::error_code ec;
    if (std::filesystem::exists(m.path, ec)) {
      // Replace only an earlier PNG sequence, never a directory holding anything else.
      if (!std::filesystem::is_directory(m.path, ec)) m.fail("exists and is not a directory (png output is a directory)");
      for (const auto& e : std::filesystem::directory_iterator(m.path, ec)) {
        const std::string name = e.path().filename().string();
        if (!(name.size() == 16 && name.starts_with("frame_") && name.ends_with(".png")))
          m.fail(fmt::format("exists and holds '{}', not only frame_NNNNNN.png; refusing to replace it", name));
      }
      std::filesystem::remove_all(m.path, ec);
    }
    std::filesystem::rename(m.tmp, m.path);
  }
  m.finished = true;
  return m.frames;
}

AsyncVideoEncoder::AsyncVideoEncoder(const std::filesystem::path& path, VideoOptions options,
                                     const VideoMetadata& metadata, std::size_t queue_depth)
    : encoder_(path, std::move(options), metadata), depth_(std::max<std::size_t>(1, queue_depth)) {
  worker_ = std::thread([this] { run(); });
}

AsyncVideoEncoder::~AsyncVideoEncoder() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
    queue_.clear();
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void AsyncVideoEncoder::run() {
  for (;;) {
    Image img;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return closing_ || !queue_.empty(); });
      if (queue_.empty()) return;
      img = std::move(queue_.front());
      queue_.pop_front();
    }
    cv_.notify_all();
    try {
      encoder_.add_frame(img);
    } catch (...) {
      std::lock_guard lock(mutex_);
      error_ = std::current_exception();
      closing_ = true;
      queue_.clear();
      cv_.notify_all();
      return;
    }
    std::lock_guard lock(mutex_);
    free_.push_back(std::move(img));
  }
}

Image AsyncVideoEncoder::acquire() {
  std::lock_guard lock(mutex_);
  if (free_.empty()) return Image();
  Image img = std::move(free_.back());
  free_.pop_back();
  return img;
}

void AsyncVideoEncoder::add_frame(Image frame) {
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return error_ || queue_.size() < depth_; });
  if (error_) std::rethrow_exception(error_);
  queue_.push_back(std::move(frame));
  lock.unlock();
  cv_.notify_all();
}

std::int64_t AsyncVideoEncoder::finish() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;  // the worker drains the queue, then returns
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
  if (error_) std::rethrow_exception(error_);
  return encoder_.finish();
}

}  // namespace hopperflow::render
