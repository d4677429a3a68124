#include "core/video/frame_index.h"

#include <cmath>

namespace egonav::video::detail {

double FrameIndex::Record(int64_t index, double raw_ms, bool* mismatch) {
  std::lock_guard lock(mutex_);
  auto size = static_cast<int64_t>(entries_.size());
  if (index < size) {
    const Entry& e = entries_[static_cast<size_t>(index)];
    if (mismatch) *mismatch = std::abs(e.raw_ms - raw_ms) > 1e-6;
    return e.t_s;
  }
  if (mismatch) *mismatch = false;
  Entry e;
  e.raw_ms = raw_ms;
  double t = raw_ms / 1000.0;
  if (size == 0) {
    e.matchable = true;
  } else {
    double last_t = entries_.back().t_s;
    if (!(t > last_t)) {
      t = last_t + (last_dt_s_ > 0 ? last_dt_s_ : 1.0 / nominal_fps_);
    } else {
      last_dt_s_ = t - last_t;
      e.matchable = true;
    }
  }
  e.t_s = t;
  entries_.push_back(e);
  return t;
}

std::optional<int64_t> FrameIndex::FindByRawMs(double raw_ms, int64_t min_index) const {
  std::lock_guard lock(mutex_);
  // Linear: even 36000 entries take some microseconds, far below one decode.
  for (size_t i = static_cast<size_t>(std::max<int64_t>(0, min_index)); i < entries_.size(); ++i)
    if (entries_[i].matchable && std::abs(entries_[i].raw_ms - raw_ms) <= 1e-6) return static_cast<int64_t>(i);
  return std::nullopt;
}

std::optional<FrameIndex::Entry> FrameIndex::At(int64_t index) const {
  std::lock_guard lock(mutex_);
  if (index < 0 || index >= static_cast<int64_t>(entries_.size())) return std::nullopt;
  return entries_[static_cast<size_t>(index)];
}

int64_t FrameIndex::Size() const {
  std::lock_guard lock(mutex_);
  return static_cast<int64_t>(entries_.size());
}

void FrameIndex::MarkComplete(int64_t count) {
  std::lock_guard lock(mutex_);
  if (count == static_cast<int64_t>(entries_.size())) complete_count_ = count;
}

std::optional<int64_t> FrameIndex::CompleteCount() const {
  std::lock_guard lock(mutex_);
  return complete_count_;
}

}  // namespace egonav::video::detail
