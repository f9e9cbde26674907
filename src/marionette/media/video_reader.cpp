#include "marionette/media/video_reader.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

#include <fmt/format.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/avutil.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/media/image_file.hpp"

namespace marionette {
namespace {

std::string av_error_text(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

// FFmpeg logs warnings about damaged data to stderr; our messages say what matters.
void quiet_ffmpeg() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_QUIET); });
}

double seconds(std::int64_t ticks, AVRational base) { return static_cast<double>(ticks) * av_q2d(base); }

}  // namespace

struct VideoReader::State {
  std::string name;
  VideoInfo info;
  int out_width = 0, out_height = 0;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVPacket* packet = nullptr;
  AVFrame* frame = nullptr;
  SwsContext* scaler = nullptr;
  int stream = -1;
  AVRational time_base{0, 1};
  std::int64_t start = 0;  // the stream's first timestamp
  std::int64_t packets = 0, frames = 0;
  double last_time = 0;
  bool input_done = false, finished = false;

  ~State() {
    sws_freeContext(scaler);
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    avformat_close_input(&format);
  }

  [[noreturn]] void fail(std::string_view expected, std::string_view found) const {
    throw InputError(fmt::format("{}: expected {}, found {}", name, expected, found));
  }

  [[noreturn]] void fail_decoding(int code) const {
    fail("video data that decodes",
         fmt::format("damaged data after frame {} ({:.3f} s): {}", frames, last_time, av_error_text(code)));
  }

  void convert(VideoFrame& out) {
    const auto source = static_cast<AVPixelFormat>(frame->format);
    // Area averaging: frames are mostly made smaller, where it does not alias, and it costs less than
    // bilinear here (vtest.avi to 640x480: 1.13 against 1.66 ms, bench/media).
    scaler = sws_getCachedContext(scaler, frame->width, frame->height, source, out_width, out_height, AV_PIX_FMT_RGB24,
                                  SWS_AREA, nullptr, nullptr, nullptr);
    if (scaler == nullptr)
      fail("frames of a pixel format FFmpeg converts to RGB",
           fmt::format("{}x{} {}", frame->width, frame->height, av_get_pix_fmt_name(source)));
    // The frame's own colour matrix and range (BT.709 for HD, full range for JPEG-like streams).
    const int space = frame->colorspace == AVCOL_SPC_UNSPECIFIED ? SWS_CS_DEFAULT : frame->colorspace;
    sws_setColorspaceDetails(scaler, sws_getCoefficients(space), frame->color_range == AVCOL_RANGE_JPEG,
                             sws_getCoefficients(SWS_CS_DEFAULT), 1, 0, 1 << 16, 1 << 16);
    out.image.width = out_width;
    out.image.height = out_height;
    out.image.pixels.resize(static_cast<std::size_t>(out_width) * out_height * 3);
    std::uint8_t* planes[4] = {out.image.pixels.data(), nullptr, nullptr, nullptr};
    int strides[4] = {out_width * 3, 0, 0, 0};
    sws_scale(scaler, frame->data, frame->linesize, 0, frame->height, planes, strides);

    const std::int64_t ts = frame->best_effort_timestamp;
    double time = ts == AV_NOPTS_VALUE ? (info.fps > 0 ? static_cast<double>(frames) / info.fps : last_time)
                                       : seconds(ts - start, time_base);
    if (!std::isfinite(time) || time < last_time) time = last_time;
    out.time = last_time = time;
    out.index = frames++;
  }
};

VideoReader::VideoReader(const std::filesystem::path& path, const VideoReaderOptions& options)
    : state_(std::make_unique<State>()) {
  quiet_ffmpeg();
  State& s = *state_;
  s.name = path.string();
  require_readable_file(path);  // no folder, FIFO or device: FFmpeg would block on some
  // The file protocol only, so that neither a name like "http://..." nor a playlist inside reaches further.
  AVDictionary* settings = nullptr;
  av_dict_set(&settings, "protocol_whitelist", "file", 0);
  const std::string url = "file:" + std::filesystem::absolute(path).string();
  int r = avformat_open_input(&s.format, url.c_str(), nullptr, &settings);
  av_dict_free(&settings);
  if (r < 0) s.fail("a video file", fmt::format("data FFmpeg cannot read ({})", av_error_text(r)));
  r = avformat_find_stream_info(s.format, nullptr);
  if (r < 0) s.fail("a video file", fmt::format("streams FFmpeg cannot read ({})", av_error_text(r)));
  const AVCodec* decoder = nullptr;
  s.stream = av_find_best_stream(s.format, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
  if (s.stream == AVERROR_STREAM_NOT_FOUND)
    s.fail("a video stream", fmt::format("none among its {} streams", s.format->nb_streams));
  if (s.stream < 0 || decoder == nullptr) {  // a video stream, but no decoder for it: name its codec
    for (unsigned i = 0; i < s.format->nb_streams; ++i)
      if (s.format->streams[i]->codecpar->codec_type == AVMEDIA_TYPE_VIDEO)
        s.fail("a video codec FFmpeg decodes",
               fmt::format("\"{}\"", avcodec_get_name(s.format->streams[i]->codecpar->codec_id)));
    s.fail("a video stream FFmpeg decodes", av_error_text(s.stream));
  }
  const AVStream* st = s.format->streams[s.stream];
  s.info.codec = avcodec_get_name(st->codecpar->codec_id);
  s.info.width = st->codecpar->width;
  s.info.height = st->codecpar->height;
  if (s.info.width < 1 || s.info.height < 1 || s.info.width > kMaxImageSide || s.info.height > kMaxImageSide)
    s.fail(fmt::format("frames of 1 to {} pixels a side", kMaxImageSide),
           fmt::format("{}x{}", s.info.width, s.info.height));
  const AVRational rate = av_guess_frame_rate(s.format, const_cast<AVStream*>(st), nullptr);
  if (rate.num > 0 && rate.den > 0) s.info.fps = av_q2d(rate);
  s.time_base = st->time_base;
  s.start = st->start_time == AV_NOPTS_VALUE ? 0 : st->start_time;
  if (st->duration != AV_NOPTS_VALUE && st->duration > 0)
    s.info.duration = seconds(st->duration, st->time_base);
  else if (s.format->duration != AV_NOPTS_VALUE && s.format->duration > 0)
    s.info.duration = static_cast<double>(s.format->duration) / AV_TIME_BASE;
  if (st->nb_frames > 0) s.info.frame_count = st->nb_frames;

  s.codec = avcodec_alloc_context3(decoder);
  s.packet = av_packet_alloc();
  s.frame = av_frame_alloc();
  if (s.codec == nullptr || s.packet == nullptr || s.frame == nullptr) throw std::bad_alloc();
  r = avcodec_parameters_to_context(s.codec, st->codecpar);
  if (r >= 0) {
    s.codec->thread_count = std::max(options.threads, 0);
    s.codec->thread_type = FF_THREAD_FRAME | FF_THREAD_SLICE;
    r = avcodec_open2(s.codec, decoder, nullptr);
  }
  if (r < 0) s.fail(fmt::format("a {} stream FFmpeg can decode", s.info.codec), av_error_text(r));

  s.out_width = options.width, s.out_height = options.height;
  if (s.out_width <= 0 && s.out_height <= 0) {
    s.out_width = s.info.width, s.out_height = s.info.height;
  } else if (s.out_height <= 0) {
    s.out_height =
        std::max(1, static_cast<int>(std::lround(static_cast<double>(s.out_width) * s.info.height / s.info.width)));
  } else if (s.out_width <= 0) {
    s.out_width =
        std::max(1, static_cast<int>(std::lround(static_cast<double>(s.out_height) * s.info.width / s.info.height)));
  }
  if (s.out_width > kMaxImageSide || s.out_height > kMaxImageSide)
    throw std::invalid_argument(fmt::format("VideoReader: an output of {}x{}", s.out_width, s.out_height));
}

VideoReader::~VideoReader() = default;
VideoReader::VideoReader(VideoReader&&) noexcept = default;
VideoReader& VideoReader::operator=(VideoReader&&) noexcept = default;

const VideoInfo& VideoReader::info() const { return state_->info; }
int VideoReader::output_width() const { return state_->out_width; }
int VideoReader::output_height() const { return state_->out_height; }

bool VideoReader::next(VideoFrame& out) {
  State& s = *state_;
  if (s.finished) return false;
  // Each pass takes a frame, or reads one packet, or (once) tells the decoder the input has ended: a file
  // that ends early cannot keep the loop going.
  for (;;) {
    int r = avcodec_receive_frame(s.codec, s.frame);
    if (r == 0) {
      // Decoders conceal damaged data (a flipped byte, a frame cut off) rather than fail; we refuse it.
      if (s.frame->decode_error_flags != 0 || (s.frame->flags & AV_FRAME_FLAG_CORRUPT) != 0)
        s.fail("video data that decodes",
               fmt::format("damaged data in frame {} (errors FFmpeg had to conceal)", s.frames));
      s.convert(out);
      av_frame_unref(s.frame);
      return true;
    }
    if (r == AVERROR_EOF || (r == AVERROR(EAGAIN) && s.input_done)) {
      s.finished = true;
      if (s.info.frame_count && s.packets < *s.info.frame_count)
        s.fail(fmt::format("{} frames (the container's count)", *s.info.frame_count),
               fmt::format("{}: the file is cut short or damaged", s.packets));
      return false;
    }
    if (r != AVERROR(EAGAIN)) s.fail_decoding(r);
    r = av_read_frame(s.format, s.packet);
    if (r == AVERROR_EOF) {
      s.input_done = true;
      r = avcodec_send_packet(s.codec, nullptr);  // drain the frames still inside
      if (r < 0 && r != AVERROR_EOF) s.fail_decoding(r);
      continue;
    }
    if (r < 0) s.fail("more video data", fmt::format("a read error after frame {} ({})", s.frames, av_error_text(r)));
    if (s.packet->stream_index == s.stream) {
      ++s.packets;
      r = avcodec_send_packet(s.codec, s.packet);
      if (r < 0) {
        av_packet_unref(s.packet);
        s.fail_decoding(r);
      }
    }
    av_packet_unref(s.packet);
  }
}

}  // namespace marionette
