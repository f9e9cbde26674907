#pragma once
// The first frames of a video as RGB images, decoded by FFmpeg's libraries: for this test only (media/ owns
// video reading; this stays until the estimator's tests can use its reader). Empty where the file cannot be
// decoded.
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include <memory>
#include <string>
#include <vector>

#include "marionette/media/image.hpp"

namespace marionette::testing {

inline std::vector<RgbImage> first_video_frames(const std::string& path, int count) {
  std::vector<RgbImage> frames;
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) != 0) return frames;
  const std::unique_ptr<AVFormatContext*, void (*)(AVFormatContext**)> close_format(&format, avformat_close_input);
  if (avformat_find_stream_info(format, nullptr) < 0) return frames;
  const int stream = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (stream < 0) return frames;
  const AVCodec* codec = avcodec_find_decoder(format->streams[stream]->codecpar->codec_id);
  AVCodecContext* context = avcodec_alloc_context3(codec);
  const std::unique_ptr<AVCodecContext*, void (*)(AVCodecContext**)> free_context(&context, avcodec_free_context);
  if (!codec || avcodec_parameters_to_context(context, format->streams[stream]->codecpar) < 0 ||
      avcodec_open2(context, codec, nullptr) < 0)
    return frames;
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  SwsContext* scale = nullptr;
  const auto receive = [&] {
    while (static_cast<int>(frames.size()) < count && avcodec_receive_frame(context, frame) == 0) {
      RgbImage image{frame->width, frame->height,
                     std::vector<std::uint8_t>(static_cast<std::size_t>(frame->width) * frame->height * 3)};
      scale =
          sws_getCachedContext(scale, frame->width, frame->height, static_cast<AVPixelFormat>(frame->format),
                               frame->width, frame->height, AV_PIX_FMT_RGB24, SWS_BILINEAR, nullptr, nullptr, nullptr);
      std::uint8_t* planes[1] = {image.pixels.data()};
      const int strides[1] = {frame->width * 3};
      sws_scale(scale, frame->data, frame->linesize, 0, frame->height, planes, strides);
      frames.push_back(std::move(image));
    }
  };
  while (static_cast<int>(frames.size()) < count && av_read_frame(format, packet) == 0) {
    if (packet->stream_index == stream && avcodec_send_packet(context, packet) == 0) receive();
    av_packet_unref(packet);
  }
  sws_freeContext(scale);
  av_frame_free(&frame);
  av_packet_free(&packet);
  return frames;
}

}  // namespace marionette::testing
