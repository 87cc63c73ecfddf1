#pragma once
// Decodes a movie back to RGBA frames with libavformat/libavcodec (tests only).
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "render/image.h"

namespace hopperflow::testing {

using render::Image;
namespace fs = std::filesystem;

struct Decoded {
  std::vector<Image> frames;
  double duration = 0;  // seconds, from the container
  AVColorPrimaries primaries = AVCOL_PRI_UNSPECIFIED;
  AVColorSpace colorspace = AVCOL_SPC_UNSPECIFIED;
  AVColorTransferCharacteristic trc = AVCOL_TRC_UNSPECIFIED;
  AVColorRange range = AVCOL_RANGE_UNSPECIFIED;
  std::string codec;
};

inline Decoded decode(const fs::path& path) {
  Decoded out;
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, path.c_str(), nullptr, nullptr) < 0) throw Error("cannot open " + path.string());
  avformat_find_stream_info(fmt, nullptr);
  const int si = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  AVStream* st = fmt->streams[si];
  out.duration = fmt->duration / static_cast<double>(AV_TIME_BASE);
  out.primaries = st->codecpar->color_primaries;
  out.colorspace = st->codecpar->color_space;
  out.trc = st->codecpar->color_trc;
  out.range = st->codecpar->color_range;
  const AVCodec* dec = avcodec_find_decoder(st->codecpar->codec_id);
  out.codec = dec->name;
  AVCodecContext* c = avcodec_alloc_context3(dec);
  avcodec_parameters_to_context(c, st->codecpar);
  avcodec_open2(c, dec, nullptr);
  AVPacket* pkt = av_packet_alloc();
  AVFrame* f = av_frame_alloc();
  SwsContext* sws = nullptr;
  auto receive = [&] {
    while (avcodec_receive_frame(c, f) == 0) {
      if (!sws) {
        sws = sws_getContext(f->width, f->height, static_cast<AVPixelFormat>(f->format), f->width, f->height,
                             AV_PIX_FMT_RGBA, SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
        sws_setColorspaceDetails(sws, sws_getCoefficients(SWS_CS_ITU709), 0, sws_getCoefficients(SWS_CS_ITU709), 1, 0,
                                 1 << 16, 1 << 16);
      }
      Image img(f->width, f->height);
      std::uint8_t* dst[1] = {img.pixels.data()};
      const int stride[1] = {img.width * 4};
      sws_scale(sws, f->data, f->linesize, 0, f->height, dst, stride);
      out.frames.push_back(std::move(img));
    }
  };
  while (av_read_frame(fmt, pkt) >= 0) {
    if (pkt->stream_index == si) {
      avcodec_send_packet(c, pkt);
      receive();
    }
    av_packet_unref(pkt);
  }
  avcodec_send_packet(c, nullptr);
  receive();
  sws_freeContext(sws);
  av_frame_free(&f);
  av_packet_free(&pkt);
  avcodec_free_context(&c);
  avformat_close_input(&fmt);
  return out;
}

}  // namespace hopperflow::testing
