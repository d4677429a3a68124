// Internal: the frame index of a video file (frame number -> timestamp), grown
// as frames are decoded, shared between a VideoFileSource and a background
// IndexFrames() call. Not part of the public API.
//
// Each entry keeps the raw CAP_PROP_POS_MSEC that OpenCV reported for the
// frame (what a frame decoded after a seek is recognised by) and the delivered
// timestamp t_s. The timestamp rule is the one sequential reading always had:
// a frame whose raw time does not increase (OpenCV 4.6 reports 0 for frames
// drained from the decoder at the end) continues at the last frame interval.
// Entries are appended strictly in frame order, so whoever appends frame k
// computes the same t_s; that is what makes timestamps after a seek equal to
// those of a sequential read.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

namespace egonav::video::detail {

class FrameIndex {
 public:
  // `nominal_fps`: container rate, for the interval of drained frames when no
  // interval has been seen yet.
  explicit FrameIndex(double nominal_fps) : nominal_fps_(nominal_fps > 0 ? nominal_fps : 30.0) {}

  struct Entry {
    double raw_ms = 0;  // CAP_PROP_POS_MSEC as reported
    double t_s = 0;     // delivered timestamp
    bool matchable = false;  // raw_ms increases over all earlier frames: identifies the frame
  };

  // Records frame `index` seen with `raw_ms` and returns its delivered
  // timestamp. Frames already indexed keep their entry; `*mismatch` (if given)
  // is set when the stored raw time differs from `raw_ms` (the caller is not
  // where it thinks it is). `index` must be <= Size().
  double Record(int64_t index, double raw_ms, bool* mismatch = nullptr);

  // The frame whose raw time is `raw_ms`, among matchable frames >= `min_index`.
  std::optional<int64_t> FindByRawMs(double raw_ms, int64_t min_index) const;

  std::optional<Entry> At(int64_t index) const;
  int64_t Size() const;
  // Called when a sequential read from frame 0 ended after `count` frames.
  void MarkComplete(int64_t count);
  // The exact frame count once some sequential read reached the end.
  std::optional<int64_t> CompleteCount() const;

 private:
  mutable std::mutex mutex_;
  double nominal_fps_;
  std::vector<Entry> entries_;
  double last_matchable_ms_ = 0;
  double last_dt_s_ = 0;  // interval before the last frame with an increasing time
  std::optional<int64_t> complete_count_;
};

}  // namespace egonav::video::detail
