// Decoded video frames for the viewer: an LRU of frames at display resolution
// filled by a background thread that decodes ahead of the playhead, so
// stepping and playing never wait on the decoder and seeks wait once.
//
// The worker owns its FrameSource (core/video). Requests name the frame the
// user looks at; the worker decodes it first, then the next `ahead_frames`.
// Any jump uses FrameSource::Seek, which decodes through (no colour conversion) when the
// target is ahead in the same GOP and otherwise seeks to the keyframe.
//
//   FrameCache cache(session.source.path, {});
//   if (auto img = cache.Get(frame)) texture.Upload(*img);   // non-blocking
//   auto img = cache.Wait(frame, 5.0);                        // scripts, screenshots
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>

#include <opencv2/core.hpp>

#include "core/video/frame_source.h"

namespace egonav::ui {

struct FrameCacheOptions {
  int display_width_px = 1280;  // frames are resized to this width (0 = native)
  int capacity_frames = 120;    // LRU size, frames (~330 MB at 1280x720 BGR)
  int ahead_frames = 45;        // decoded past the requested frame, frames
  // After a seek lands, decoding ahead waits this long for the next request,
  // milliseconds (0 = at once). Someone scrubbing asks for a new frame every
  // UI frame, and the first frame decoded after a seek refills the decoder's
  // frame threads and reorder delay (~20 ms at 1080p, not interruptible),
  // which the next seek would wait for. A new request ends the wait at once,
  // so stepping on from the frame is not delayed; while playing
  // (FrameCache::SetPlaying) there is no wait.
  int settle_after_seek_ms = 40;
  // While paused, decode ahead at all. The scrub proxy's cache turns this
  // off: while paused its frames stand in only until the exact frame is
  // decoded, so decoding past them would take CPU from that decode (20 s
  // 1080p60 walk, 200 random seeks: exact frame p95 146-159 ms with it,
  // 134-149 without) and serve nobody; someone dragging the playhead asks
  // again before the settle time is over anyway.
  bool decode_ahead_while_paused = true;
  // Called on the worker thread when the frame last asked for by Get() has
  // been decoded (the UI loop sleeps until then instead of redrawing).
  std::function<void()> on_ready;
};

struct FrameCacheStats {
  int64_t hits = 0, misses = 0, decoded = 0, seeks = 0;
};

class FrameCache {
 public:
  // Opens the video on the calling thread (throws Error naming the file).
  FrameCache(const std::filesystem::path& video, const FrameCacheOptions& options = {});
  ~FrameCache();
  FrameCache(const FrameCache&) = delete;
  FrameCache& operator=(const FrameCache&) = delete;

  // The frame if decoded; otherwise null, and the worker is told to get it.
  std::shared_ptr<const cv::Mat> Get(int64_t index);
  // Blocks until the frame is decoded, the stream ends, or `timeout_s` passes.
  std::shared_ptr<const cv::Mat> Wait(int64_t index, double timeout_s);
  // While playing, the frames after a seek are wanted at once: decoding ahead
  // does not wait for the next request (settle_after_seek_ms).
  void SetPlaying(bool playing);
  const video::VideoInfo& Info() const { return info_; }
  FrameCacheStats Stats() const;
  std::string LastError() const;
  // Whether the decoder found the file ending before `index` (a truncated
  // file, or frames the session has and this file not): it never comes.
  bool PastEnd(int64_t index) const;

 private:
  void Run();
  std::shared_ptr<const cv::Mat> Lookup(int64_t index);  // requires mu_
  void Insert(int64_t index, cv::Mat image);             // requires mu_

  FrameCacheOptions options_;
  std::unique_ptr<video::FrameSource> source_;
  video::VideoInfo info_;
  int64_t next_index_ = 0;  // what source_->Next() returns (worker only)

  mutable std::mutex mu_;
  std::condition_variable wake_, decoded_;
  int64_t target_ = 0;
  uint64_t target_serial_ = 0;
  bool playing_ = false;
  int64_t end_index_ = -1;  // first index past the end, once known
  std::list<int64_t> lru_;  // front = most recent
  struct Entry {
    std::shared_ptr<const cv::Mat> image;
    std::list<int64_t>::iterator lru_it;
  };
  std::unordered_map<int64_t, Entry> frames_;
  FrameCacheStats stats_;
  std::string error_;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace egonav::ui
