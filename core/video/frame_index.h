// Internal: the frame index of a video file (frame number -> timestamp),
// shared between a VideoFileSource, its packet-index thread and a background
// IndexFrames() call. Not part of the public API.
//
// Each entry keeps the raw time the decoder reported for the frame
// (AvDecoder::FrameMs, what a frame decoded after a seek is recognised by) and
// the delivered timestamp t_s. The index is filled in one go from the demuxed
// packets (Fill: every frame's exact presentation time and the keyframes, no
// decoding) and, where that is not possible or not done yet, grown as frames
// are decoded (Record). Grown by decoding, a frame whose raw time does not
// increase (a frame without timestamp reports 0) continues at the last frame
// interval. Entries are appended strictly in frame order, so whoever appends
// frame k computes the same t_s; that is what makes timestamps after a seek
// equal to those of a sequential read.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

namespace egonav::video::detail {

struct PacketIndex;

class FrameIndex {
 public:
  // `nominal_fps`: container rate, for the interval of frames without
  // timestamp when no interval has been seen yet.
  explicit FrameIndex(double nominal_fps) : nominal_fps_(nominal_fps > 0 ? nominal_fps : 30.0) {}

  struct Entry {
    double raw_ms = 0;  // decoder's time as reported (from packets: as it will be reported)
    double t_s = 0;     // delivered timestamp
    bool matchable = false;  // raw_ms increases over all earlier frames: identifies the frame
  };

  // Records frame `index` seen with `raw_ms` and returns its delivered
  // timestamp. Frames already indexed keep their entry; `*mismatch` (if given)
  // is set when `raw_ms` identifies a frame (it increases over the previous
  // entry) and differs from the stored raw time (the caller is not where it
  // thinks it is). `index` must be <= Size().
  double Record(int64_t index, double raw_ms, bool* mismatch = nullptr);

  // Replaces the index by the demuxed packets' one. False (index unchanged)
  // when the frames decoded so far disagree with the packets: the packets'
  // timestamps are then not what the decoder reports, and decoding stays the
  // authority.
  bool Fill(const PacketIndex& packets);
  // Whether Fill succeeded: all timestamps and keyframes are known.
  bool HasPackets() const;
  // The last keyframe at or before `index`; nullopt when keyframes are unknown.
  std::optional<int64_t> KeyframeAtOrBefore(int64_t index) const;

  // The frame whose raw time is `raw_ms`, among matchable frames >= `min_index`.
  std::optional<int64_t> FindByRawMs(double raw_ms, int64_t min_index) const;

  std::optional<Entry> At(int64_t index) const;
  int64_t Size() const;
  // Called when decoding ended after `count` frames (a read from frame 0, or
  // from an identified frame after a seek).
  void MarkComplete(int64_t count);
  // The exact frame count once some read reached the end.
  std::optional<int64_t> CompleteCount() const;

 private:
  mutable std::mutex mutex_;
  double nominal_fps_;
  std::vector<Entry> entries_;
  std::vector<int64_t> keyframes_;  // ascending; filled with the packets
  bool has_packets_ = false;
  double last_dt_s_ = 0;  // interval before the last frame with an increasing time
  std::optional<int64_t> complete_count_;
};

}  // namespace egonav::video::detail
