#include "ui/app/frame_cache.h"

#include <chrono>
#include <limits>
#include <optional>

#include "core/util/error.h"

namespace egonav::ui {

FrameCache::FrameCache(const std::filesystem::path& video, const FrameCacheOptions& options) : options_(options) {
  video::VideoReadOptions read;
  read.resize_width_px = options.display_width_px;
  read.scale_while_converting = true;  // a frame for the screen: one libswscale pass
  source_ = video::OpenFrameSource(video, read);
  info_ = source_->Info();
  if (info_.width > 0 && info_.width <= options.display_width_px) {
    // Already small: decode at native size (no resize cost).
    read.resize_width_px = 0;
    source_ = video::OpenFrameSource(video, read);
  }
  worker_ = std::thread([this] { Run(); });
}

FrameCache::~FrameCache() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

std::shared_ptr<const cv::Mat> FrameCache::Lookup(int64_t index) {
  auto it = frames_.find(index);
  if (it == frames_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second.lru_it);
  return it->second.image;
}

void FrameCache::Insert(int64_t index, cv::Mat image) {
  if (frames_.count(index)) return;
  lru_.push_front(index);
  frames_[index] = Entry{std::make_shared<const cv::Mat>(std::move(image)), lru_.begin()};
  while (static_cast<int>(frames_.size()) > options_.capacity_frames) {
    frames_.erase(lru_.back());
    lru_.pop_back();
  }
}

std::shared_ptr<const cv::Mat> FrameCache::Get(int64_t index) {
  std::lock_guard lock(mu_);
  auto image = Lookup(index);
  image ? ++stats_.hits : ++stats_.misses;
  if (target_ != index) {
    target_ = index;
    ++target_serial_;
    wake_.notify_one();
  } else if (!image) {
    wake_.notify_one();
  }
  return image;
}

std::shared_ptr<const cv::Mat> FrameCache::Wait(int64_t index, double timeout_s) {
  std::unique_lock lock(mu_);
  if (target_ != index) {
    target_ = index;
    ++target_serial_;
  }
  wake_.notify_one();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::shared_ptr<const cv::Mat> image;
  decoded_.wait_until(lock, deadline, [&] {
    image = Lookup(index);
    return image || (end_index_ >= 0 && index >= end_index_) || !error_.empty();
  });
  return image;
}

void FrameCache::SetPlaying(bool playing) {
  std::lock_guard lock(mu_);
  if (playing_ == playing) return;
  playing_ = playing;
  wake_.notify_one();
}

FrameCacheStats FrameCache::Stats() const {
  std::lock_guard lock(mu_);
  return stats_;
}

std::string FrameCache::LastError() const {
  std::lock_guard lock(mu_);
  return error_;
}

bool FrameCache::PastEnd(int64_t index) const {
  std::lock_guard lock(mu_);
  return end_index_ >= 0 && index >= end_index_;
}

void FrameCache::Run() {
  std::unique_lock lock(mu_);
  while (!stop_) {
    // The first frame in [target, target + ahead] not yet decoded.
    int64_t want = -1;
    const int64_t target = target_;
    const int64_t ahead = playing_ || options_.decode_ahead_while_paused ? options_.ahead_frames : 0;
    for (int64_t i = target; i <= target + ahead; ++i) {
      if (end_index_ >= 0 && i >= end_index_) break;
      if (!frames_.count(i)) {
        want = i;
        break;
      }
    }
    if (want < 0 || !error_.empty()) {
      wake_.wait(lock, [&] {
        return stop_ || target_ != target || (want >= 0 && error_.empty()) || (playing_ && ahead < options_.ahead_frames);
      });
      if (want >= 0 && !error_.empty() && target_ == target) wake_.wait(lock, [&] { return stop_ || target_ != target; });
      continue;
    }
    const uint64_t serial = target_serial_;
    lock.unlock();
    std::optional<video::VideoFrame> frame;
    std::string error;
    bool sought = false;
    try {
      // Frames between the decoder and `want` are never wanted (those at or
      // after `target` are cached): FrameSource::Seek gets past them grabbing
      // only (no conversion or resize), decoding through or jumping to a
      // keyframe, whichever decodes less.
      if (want != next_index_) {
        sought = true;
        if (!source_->Seek(want)) next_index_ = -1;
        else next_index_ = want;
      }
      // Decode through to `want`, keeping frames inside the requested window.
      while (next_index_ >= 0 && next_index_ <= want) {
        frame = source_->Next();
        if (!frame) {
          next_index_ = -1;
          break;
        }
        next_index_ = frame->index + 1;
        if (frame->index >= target) {
          bool asked_for;
          {
            std::lock_guard inner(mu_);
            Insert(frame->index, std::move(frame->image));
            ++stats_.decoded;
            asked_for = frame->index == target_;
          }
          if (asked_for && options_.on_ready) options_.on_ready();
        }
        if (frame->index >= want) break;
        std::lock_guard inner(mu_);
        if (target_serial_ != serial) break;  // the user moved on; re-plan
      }
    } catch (const std::exception& e) {
      error = e.what();
    }
    lock.lock();
    if (sought) ++stats_.seeks;
    if (!error.empty()) error_ = error;
    if (next_index_ < 0) {
      // End of stream (or seek past it): remember, and restart from the top next time.
      if (end_index_ < 0 || want < end_index_) end_index_ = want;
      next_index_ = std::numeric_limits<int64_t>::max() / 4;
    }
    decoded_.notify_all();
    if (sought && error_.empty() && !playing_ && options_.settle_after_seek_ms > 0)
      wake_.wait_for(lock, std::chrono::milliseconds(options_.settle_after_seek_ms),
                     [&] { return stop_ || playing_ || target_serial_ != serial; });
  }
}

}  // namespace egonav::ui
