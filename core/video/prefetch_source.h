// Decoding on its own thread: wraps any FrameSource so that the next few
// frames are decoded (and resized/converted) while the caller works on the
// current one. The queue is bounded, so memory stays at `queue_frames` frames.
//
//   auto source = egonav::video::PrefetchingSource::Wrap(
//       egonav::video::OpenFrameSource(path, {.resize_width_px = 640, .grayscale = true}));
//   while (auto frame = source->Next()) vo.AddFrame(frame->index, frame->t_s, frame->image);
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

#include "core/video/frame_source.h"

namespace egonav::video {

class PrefetchingSource : public FrameSource {
 public:
  // `queue_frames` >= 1: frames decoded ahead of the consumer.
  PrefetchingSource(std::unique_ptr<FrameSource> source, int queue_frames = 4);
  ~PrefetchingSource() override;

  static std::unique_ptr<PrefetchingSource> Wrap(std::unique_ptr<FrameSource> source, int queue_frames = 4) {
    return std::make_unique<PrefetchingSource>(std::move(source), queue_frames);
  }

  const VideoInfo& Info() const override { return info_; }
  // Rethrows, on the caller's thread, an exception the decoder thread hit.
  std::optional<VideoFrame> Next() override;
  // Stops the decoder thread, seeks the wrapped source and restarts.
  bool Seek(int64_t index) override;
  std::string EndWarning() const override;
  // The wrapped source's IndexFrames (safe beside the decoder thread).
  int64_t IndexFrames(const Progress& progress) override { return source_->IndexFrames(progress); }

  // Seconds the decoder thread spent inside the wrapped source's Next()
  // (decode + resize + conversion), for benchmarks.
  double DecodeBusySeconds() const { return decode_busy_s_.load(); }

 private:
  void Start();
  void Stop();
  void Run();

  std::unique_ptr<FrameSource> source_;
  VideoInfo info_;
  size_t capacity_;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<VideoFrame> queue_;
  bool finished_ = false;
  bool stop_ = false;
  std::exception_ptr error_;
  std::atomic<double> decode_busy_s_{0};
};

}  // namespace egonav::video
