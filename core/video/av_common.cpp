#include "core/video/av_common.h"

#include <cmath>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

namespace egonav::video::detail {
namespace {

double Seconds(AVRational r) { return r.num == 0 || r.den == 0 ? 0.0 : static_cast<double>(r.num) / r.den; }

// Streams without a start time count from 0.
int64_t StartTime(const AVStream& stream) { return stream.start_time == AV_NOPTS_VALUE ? 0 : stream.start_time; }

}  // namespace

void AvFree::operator()(AVFormatContext* format) const { avformat_close_input(&format); }
void AvFree::operator()(AVCodecContext* codec) const { avcodec_free_context(&codec); }
void AvFree::operator()(AVFrame* frame) const { av_frame_free(&frame); }
void AvFree::operator()(AVPacket* packet) const { av_packet_free(&packet); }
void AvFree::operator()(SwsContext* sws) const { sws_freeContext(sws); }

AvInput OpenVideoInput(const std::filesystem::path& path) {
  AvInput input;
  AVFormatContext* raw = nullptr;
  if (avformat_open_input(&raw, path.c_str(), nullptr, nullptr) < 0) return input;
  input.format.reset(raw);
  if (avformat_find_stream_info(raw, nullptr) < 0) {
    input.format.reset();
    return input;
  }
  input.stream_index = av_find_best_stream(raw, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (input.stream_index < 0) return input;
  input.stream = raw->streams[input.stream_index];
  for (unsigned i = 0; i < raw->nb_streams; ++i)
    if (static_cast<int>(i) != input.stream_index) raw->streams[i]->discard = AVDISCARD_ALL;
  return input;
}

double StreamTimeMs(const AVStream& stream, int64_t ts) {
  return static_cast<double>(ts - StartTime(stream)) * Seconds(stream.time_base) * 1000;
}

int64_t StreamTimestamp(const AVStream& stream, double ms) {
  const double time_base_s = Seconds(stream.time_base);
  if (time_base_s == 0) return StartTime(stream);
  return StartTime(stream) + std::llround(ms / 1000 / time_base_s);
}

}  // namespace egonav::video::detail
