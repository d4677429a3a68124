// Internal: every frame's presentation timestamp and the keyframes of a video
// file, learnt by demuxing its packets with libavformat, without decoding (a
// 10-minute 1080p60 H.264 file in about 0.3 s when it is in the page cache,
// against minutes to decode it). Not part of the public API.
//
// Packets come in decode order; with B-frames that is not presentation order,
// so the timestamps are sorted: frame k is the packet with the k-th smallest
// pts, which is the order in which the decoder delivers frames.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "core/util/progress.h"

namespace egonav::video::detail {

struct PacketIndex {
  // Per frame in presentation order, in milliseconds from the stream start
  // (StreamTimeMs of the pts), computed exactly as AvDecoder computes a
  // decoded frame's time, so that a decoded frame is recognised by comparing
  // the two.
  std::vector<double> pts_ms;
  // Frame numbers (presentation order, ascending) of keyframe packets:
  // decoding can start there.
  std::vector<int64_t> keyframes;
};

// Demuxes the best video stream of `path`. nullopt when the file cannot be
// demuxed here or its timestamps cannot identify frames (a packet without pts,
// two packets with one pts, no stream start time); callers then learn
// timestamps by decoding. Reports "index frames" progress; throws Cancelled.
std::optional<PacketIndex> ReadPacketIndex(const std::filesystem::path& path, const Progress& progress);

}  // namespace egonav::video::detail
