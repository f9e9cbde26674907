// Frames decoded per second through VideoReader (demuxing, decoding, conversion to RGB), on 1 or 2 decoding
// threads: vtest.avi at its own 768x576 and scaled, and a 640x480 H.264 clip (the size of the capture's speed
// goals) encoded at start-up from vtest.avi's frames, so that its content is a real street rather than a
// synthetic pattern that compresses to nothing.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "marionette/media/video_reader.hpp"

namespace marionette {
namespace {

const std::filesystem::path kVtest = std::filesystem::path(MARIONETTE_MEDIA_DIR) / "vtest.avi";
constexpr int kClipFrames = 300;

void check(int result, const char* what) {
  if (result < 0) throw std::runtime_error(what);
}

// vtest.avi's first 300 frames at 640x480 as H.264 (libx264, CRF 23, "medium", a keyframe every 250 frames:
// what a phone's or ffmpeg's defaults give) in an MP4 under the temp folder.
std::filesystem::path make_640x480_clip() {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "marionette-bench-640x480.mp4";
  VideoReaderOptions scaled;
  scaled.width = 640, scaled.height = 480;
  VideoReader source(kVtest, scaled);
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (codec == nullptr) codec = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (codec == nullptr) throw std::runtime_error("no H.264 encoder in this FFmpeg");
  AVFormatContext* format = nullptr;
  check(avformat_alloc_output_context2(&format, nullptr, "mp4", path.c_str()), "mp4 muxer");
  AVStream* stream = avformat_new_stream(format, nullptr);
  AVCodecContext* encoder = avcodec_alloc_context3(codec);
  encoder->width = 640, encoder->height = 480;
  encoder->pix_fmt = AV_PIX_FMT_YUV420P;
  encoder->time_base = {1, 10};
  encoder->framerate = {10, 1};
  encoder->gop_size = 250;
  if (format->oformat->flags & AVFMT_GLOBALHEADER) encoder->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(encoder->priv_data, "crf", "23", 0);
  av_opt_set(encoder->priv_data, "preset", "medium", 0);
  check(avcodec_open2(encoder, codec, nullptr), "open the encoder");
  check(avcodec_parameters_from_context(stream->codecpar, encoder), "stream parameters");
  stream->time_base = encoder->time_base;
  check(avio_open(&format->pb, path.c_str(), AVIO_FLAG_WRITE), "open the output");
  check(avformat_write_header(format, nullptr), "write the header");
  AVFrame* frame = av_frame_alloc();
  frame->width = 640, frame->height = 480, frame->format = AV_PIX_FMT_YUV420P;
  check(av_frame_get_buffer(frame, 0), "frame buffer");
  SwsContext* to_yuv =
      sws_getContext(640, 480, AV_PIX_FMT_RGB24, 640, 480, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
  AVPacket* packet = av_packet_alloc();
  const auto drain = [&] {
    while (avcodec_receive_packet(encoder, packet) == 0) {
      av_packet_rescale_ts(packet, encoder->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check(av_interleaved_write_frame(format, packet), "write a packet");
    }
  };
  VideoFrame rgb;
  for (int i = 0; i < kClipFrames && source.next(rgb); ++i) {
    check(av_frame_make_writable(frame), "writable frame");
    const std::uint8_t* planes[1] = {rgb.image.pixels.data()};
    const int strides[1] = {640 * 3};
    sws_scale(to_yuv, planes, strides, 0, 480, frame->data, frame->linesize);
    frame->pts = i;
    check(avcodec_send_frame(encoder, frame), "encode a frame");
    drain();
  }
  check(avcodec_send_frame(encoder, nullptr), "flush the encoder");
  drain();
  check(av_write_trailer(format), "write the trailer");
  av_packet_free(&packet);
  sws_freeContext(to_yuv);
  av_frame_free(&frame);
  avcodec_free_context(&encoder);
  avio_closep(&format->pb);
  avformat_free_context(format);
  return path;
}

// One frame per iteration; the file is opened again (outside the timing) when it ends.
void decode(benchmark::State& state, const std::filesystem::path& path, int width, int height) {
  if (!std::filesystem::is_regular_file(kVtest)) {
    state.SkipWithError("vtest.avi not found (Debian's opencv-doc; set -DMARIONETTE_MEDIA_DIR)");
    return;
  }
  VideoReaderOptions options;
  options.width = width, options.height = height;
  options.threads = static_cast<int>(state.range(0));
  auto reader = std::make_unique<VideoReader>(path, options);
  VideoFrame frame;
  for (auto _ : state) {
    if (!reader->next(frame)) {
      state.PauseTiming();
      reader = std::make_unique<VideoReader>(path, options);
      state.ResumeTiming();
      reader->next(frame);
    }
    benchmark::DoNotOptimize(frame.image.pixels.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(fmt::format("{}x{} {}", frame.image.width, frame.image.height, reader->info().codec));
}

void BM_DecodeVtest(benchmark::State& state) { decode(state, kVtest, 0, 0); }
void BM_DecodeVtestTo640x480(benchmark::State& state) { decode(state, kVtest, 640, 480); }
void BM_DecodeVtestTo256x192(benchmark::State& state) { decode(state, kVtest, 256, 192); }
void BM_Decode640x480H264(benchmark::State& state) {
  // Made once, removed at exit.
  static const struct Clip {
    std::filesystem::path path = std::filesystem::is_regular_file(kVtest) ? make_640x480_clip() : kVtest;
    ~Clip() {
      if (path != kVtest) std::filesystem::remove(path);
    }
  } clip;
  decode(state, clip.path, 0, 0);
}

BENCHMARK(BM_DecodeVtest)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeVtestTo640x480)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeVtestTo256x192)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Decode640x480H264)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace marionette
