#include "core/video/packet_index.h"

#include <algorithm>
#include <utility>

extern "C" {
#include <libavcodec/packet.h>
#include <libavformat/avformat.h>
}

#include "core/video/av_common.h"

namespace egonav::video::detail {

std::optional<PacketIndex> ReadPacketIndex(const std::filesystem::path& path, const Progress& progress) {
  AvInput input = OpenVideoInput(path);
  if (!input.stream) return std::nullopt;
  const AVStream* stream = input.stream;
  if (stream->start_time == AV_NOPTS_VALUE) return std::nullopt;

  AvPtr<AVPacket> packet(av_packet_alloc());
  std::vector<std::pair<int64_t, bool>> pts_key;  // decode order
  const int64_t hint = stream->nb_frames > 0 ? stream->nb_frames : -1;
  if (hint > 0) pts_key.reserve(static_cast<size_t>(hint));
  // A read error part-way (a truncated file) ends the index there, as it ends decoding.
  while (av_read_frame(input.format.get(), packet.get()) >= 0) {
    const bool ours = packet->stream_index == input.stream_index;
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
  for (size_t k = 0; k < pts_key.size(); ++k) {
    if (k > 0 && pts_key[k].first == pts_key[k - 1].first) return std::nullopt;
    index.pts_ms.push_back(StreamTimeMs(*stream, pts_key[k].first));
    if (pts_key[k].second) index.keyframes.push_back(static_cast<int64_t>(k));
  }
  progress.Update("index frames", static_cast<int64_t>(pts_key.size()), static_cast<int64_t>(pts_key.size()));
  return index;
}

}  // namespace egonav::video::detail
