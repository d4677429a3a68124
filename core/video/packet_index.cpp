#include "core/video/packet_index.h"

#include <algorithm>
#include <memory>
#include <utility>

extern "C" {
#include <libavcodec/packet.h>
#include <libavformat/avformat.h>
}

namespace egonav::video::detail {
namespace {

struct CloseInput {
  void operator()(AVFormatContext* f) const { avformat_close_input(&f); }
};
struct FreePacket {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};

// Mirrors OpenCV 4.6's r2d(): a zero denominator gives 0 rather than inf.
double Seconds(AVRational r) { return r.num == 0 || r.den == 0 ? 0.0 : static_cast<double>(r.num) / r.den; }

}  // namespace

std::optional<PacketIndex> ReadPacketIndex(const std::filesystem::path& path, const Progress& progress) {
  AVFormatContext* raw = nullptr;
  if (avformat_open_input(&raw, path.c_str(), nullptr, nullptr) < 0) return std::nullopt;
  std::unique_ptr<AVFormatContext, CloseInput> format(raw);
  if (avformat_find_stream_info(format.get(), nullptr) < 0) return std::nullopt;
  const int video = av_find_best_stream(format.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (video < 0) return std::nullopt;
  const AVStream* stream = format->streams[video];
  if (stream->start_time == AV_NOPTS_VALUE) return std::nullopt;
  // Other streams' packets are not read at all.
  for (unsigned i = 0; i < format->nb_streams; ++i)
    if (static_cast<int>(i) != video) format->streams[i]->discard = AVDISCARD_ALL;

  std::unique_ptr<AVPacket, FreePacket> packet(av_packet_alloc());
  std::vector<std::pair<int64_t, bool>> pts_key;  // decode order
  const int64_t hint = stream->nb_frames > 0 ? stream->nb_frames : -1;
  if (hint > 0) pts_key.reserve(static_cast<size_t>(hint));
  // A read error part-way (a truncated file) ends the index there, as it ends decoding.
  while (av_read_frame(format.get(), packet.get()) >= 0) {
    const bool ours = packet->stream_index == video;
    // Packets outside the edit list are decoded but never delivered as frames.
    if (ours && !(packet->flags & AV_PKT_FLAG_DISCARD)) {
      if (packet->pts == AV_NOPTS_VALUE) return std::nullopt;
      pts_key.emplace_back(packet->pts, (packet->flags & AV_PKT_FLAG_KEY) != 0);
      if (pts_key.size() % 1024 == 0) progress.Update("index frames", static_cast<int64_t>(pts_key.size()), hint);
    }
    av_packet_unref(packet.get());
  }
  if (pts_key.empty()) return std::nullopt;
  std::sort(pts_key.begin(), pts_key.end());
  PacketIndex index;
  index.pts_ms.reserve(pts_key.size());
  const double time_base_s = Seconds(stream->time_base);
  for (size_t k = 0; k < pts_key.size(); ++k) {
    if (k > 0 && pts_key[k].first == pts_key[k - 1].first) return std::nullopt;
    index.pts_ms.push_back(static_cast<double>(pts_key[k].first - stream->start_time) * time_base_s * 1000);
    if (pts_key[k].second) index.keyframes.push_back(static_cast<int64_t>(k));
  }
  progress.Update("index frames", static_cast<int64_t>(pts_key.size()), static_cast<int64_t>(pts_key.size()));
  return index;
}

}  // namespace egonav::video::detail
