// Internal: what the packet index and the decoder share on top of FFmpeg:
// owning pointers for its objects, opening a file's best video stream, and
// the one formula that turns a timestamp into milliseconds (both sides must
// compute it identically, so that a decoded frame is recognised in the
// index by its time). Not part of the public API.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>

struct AVCodecContext;
struct AVFormatContext;
struct AVFrame;
struct AVPacket;
struct AVStream;
struct SwsContext;

namespace egonav::video::detail {

// Frees each FFmpeg object the way its library wants.
struct AvFree {
  void operator()(AVFormatContext* format) const;
  void operator()(AVCodecContext* codec) const;
  void operator()(AVFrame* frame) const;
  void operator()(AVPacket* packet) const;
  void operator()(SwsContext* sws) const;
};
template <class T>
using AvPtr = std::unique_ptr<T, AvFree>;

struct AvInput {
  AvPtr<AVFormatContext> format;
  int stream_index = -1;
  AVStream* stream = nullptr;  // owned by `format`
};

// Opens `path` for demuxing, reads its stream parameters and picks the best
// video stream; the other streams are discarded (their packets are never
// read). `format` is null when FFmpeg cannot open or probe the file, `stream`
// is null when the file has no video stream.
AvInput OpenVideoInput(const std::filesystem::path& path);

// A timestamp of `stream` (in its time base) as milliseconds from the stream
// start: (ts - start_time) x time base x 1000. A zero time base gives 0 (as
// OpenCV 4.6's r2d() did, whose POS_MSEC this formula reproduces).
double StreamTimeMs(const AVStream& stream, int64_t ts);
// The timestamp StreamTimeMs maps to `ms` (exact for the times it returned).
int64_t StreamTimestamp(const AVStream& stream, double ms);

}  // namespace egonav::video::detail
