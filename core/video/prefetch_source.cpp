#include "core/video/prefetch_source.h"

#include <chrono>

namespace egonav::video {

PrefetchingSource::PrefetchingSource(std::unique_ptr<FrameSource> source, int queue_frames)
    : source_(std::move(source)), info_(source_->Info()), capacity_(std::max(1, queue_frames)) {
  Start();
}

PrefetchingSource::~PrefetchingSource() { Stop(); }

void PrefetchingSource::Start() {
  stop_ = false;
  finished_ = false;
  thread_ = std::thread([this] { Run(); });
}

void PrefetchingSource::Stop() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  queue_.clear();
}

void PrefetchingSource::Run() {
  try {
    for (;;) {
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [this] { return stop_ || queue_.size() < capacity_; });
        if (stop_) return;
      }
      auto start = std::chrono::steady_clock::now();
      std::optional<VideoFrame> frame = source_->Next();
      double busy = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      decode_busy_s_.store(decode_busy_s_.load() + busy);
      std::lock_guard lock(mutex_);
      if (!frame) {
        finished_ = true;
        changed_.notify_all();
        return;
      }
      queue_.push_back(std::move(*frame));
      changed_.notify_all();
    }
  } catch (...) {
    std::lock_guard lock(mutex_);
    error_ = std::current_exception();
    finished_ = true;
    changed_.notify_all();
  }
}

std::optional<VideoFrame> PrefetchingSource::Next() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return !queue_.empty() || finished_; });
  if (!queue_.empty()) {
    VideoFrame frame = std::move(queue_.front());
    queue_.pop_front();
    changed_.notify_all();
    return frame;
  }
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  return std::nullopt;
}

bool PrefetchingSource::Seek(int64_t index) {
  Stop();
  bool ok = source_->Seek(index);
  Start();
  return ok;
}

std::string PrefetchingSource::EndWarning() const {
  std::lock_guard lock(mutex_);
  return finished_ ? source_->EndWarning() : std::string();
}

}  // namespace egonav::video
