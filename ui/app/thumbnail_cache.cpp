#include "ui/app/thumbnail_cache.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include "core/video/frame_source.h"
#include "ui/app/workers.h"

namespace egonav::ui {

ThumbnailCache::ThumbnailCache(const std::filesystem::path& video, const ThumbnailOptions& options)
    : video_(video), options_(options) {
  worker_ = std::thread([this] { Run(); });
}

ThumbnailCache::~ThumbnailCache() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void ThumbnailCache::Request(std::vector<int64_t> frames) {
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  std::lock_guard lock(mu_);
  if (frames == wanted_) return;
  wanted_ = std::move(frames);
  ++wanted_serial_;
  wake_.notify_one();
}

std::shared_ptr<const cv::Mat> ThumbnailCache::Get(int64_t frame) const {
  std::lock_guard lock(mu_);
  auto it = thumbs_.find(frame);
  if (it == thumbs_.end()) return nullptr;
  auto& lru = const_cast<std::list<int64_t>&>(lru_);
  lru.splice(lru.begin(), lru, it->second.lru_it);
  return it->second.image;
}

bool ThumbnailCache::WaitForRequested(double timeout_s) const {
  std::unique_lock lock(mu_);
  auto all_there = [&] {
    for (int64_t f : wanted_)
      if (!thumbs_.count(f) && !(end_index_ >= 0 && f >= end_index_)) return false;
    return true;
  };
  done_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return all_there() || !error_.empty(); });
  return all_there();
}

int64_t ThumbnailCache::decoded() const {
  std::lock_guard lock(mu_);
  return decoded_;
}

std::string ThumbnailCache::LastError() const {
  std::lock_guard lock(mu_);
  return error_;
}

void ThumbnailCache::Run() {
  LowerThisThreadPriority(10);
  std::unique_ptr<video::FrameSource> source;
  int64_t next_index = 0;  // what source->Next() returns
  std::unique_lock lock(mu_);
  while (!stop_) {
    // The first wanted frame not decoded yet, preferring those at or after the
    // decoder's position (forward decoding is cheap; backward reopens the file).
    int64_t want = -1, want_behind = -1;
    for (int64_t f : wanted_) {
      if (thumbs_.count(f) || (end_index_ >= 0 && f >= end_index_)) continue;
      if (f >= next_index) {
        want = f;
        break;
      }
      if (want_behind < 0) want_behind = f;
    }
    if (want < 0) want = want_behind;
    if (want < 0 || !error_.empty()) {
      const uint64_t serial = wanted_serial_;
      wake_.wait(lock, [&] { return stop_ || wanted_serial_ != serial; });
      continue;
    }
    lock.unlock();
    std::optional<video::VideoFrame> frame;
    std::string error;
    bool ended = false;
    try {
      if (!source) {
        video::VideoReadOptions read;
        read.resize_width_px = options_.width_px;
        read.scale_while_converting = true;
        source = video::OpenFrameSource(video_, read);
      }
      if (want != next_index && !source->Seek(want)) ended = true;
      if (!ended) {
        frame = source->Next();
        if (!frame) ended = true;
        else next_index = frame->index + 1;
      }
    } catch (const std::exception& e) {
      error = e.what();
    }
    lock.lock();
    if (!error.empty()) {
      error_ = error;
    } else if (ended) {
      if (end_index_ < 0 || want < end_index_) end_index_ = want;
      next_index = 0;
      source.reset();  // reopen from the start next time
    } else if (!thumbs_.count(frame->index)) {
      lru_.push_front(frame->index);
      thumbs_[frame->index] = Entry{std::make_shared<const cv::Mat>(std::move(frame->image)), lru_.begin()};
      ++decoded_;
      while (thumbs_.size() > options_.capacity) {
        thumbs_.erase(lru_.back());
        lru_.pop_back();
      }
      if (options_.on_ready) {
        lock.unlock();
        options_.on_ready();
        lock.lock();
      }
    }
    done_.notify_all();
  }
}

}  // namespace egonav::ui
