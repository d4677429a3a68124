#include "core/video/frame_index.h"

#include <algorithm>
#include <cmath>

#include "core/video/packet_index.h"

namespace egonav::video::detail {

// Both sides compute raw times with the same formula from the same integers;
// the tolerance is only a guard against printing-level noise.
constexpr double kSameMs = 1e-6;

double FrameIndex::Record(int64_t index, double raw_ms, bool* mismatch) {
  std::lock_guard lock(mutex_);
  auto size = static_cast<int64_t>(entries_.size());
  if (index < size) {
    const Entry& e = entries_[static_cast<size_t>(index)];
    // A frame without timestamp reports 0 (or a repeated time): it
    // identifies nothing, so it cannot disagree.
    const bool identifies = index == 0 || raw_ms > entries_[static_cast<size_t>(index - 1)].raw_ms;
    if (mismatch) *mismatch = identifies && std::abs(e.raw_ms - raw_ms) > kSameMs;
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

bool FrameIndex::Fill(const PacketIndex& packets) {
  std::lock_guard lock(mutex_);
  const size_t n = packets.pts_ms.size();
  if (entries_.size() > n) return false;
  for (size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].matchable && std::abs(entries_[i].raw_ms - packets.pts_ms[i]) > kSameMs) return false;
  std::vector<Entry> filled(n);
  for (size_t i = 0; i < n; ++i) {
    filled[i].raw_ms = packets.pts_ms[i];
    filled[i].t_s = packets.pts_ms[i] / 1000.0;  // as Record computes it for a decoded frame
    filled[i].matchable = true;                  // packet pts are distinct and sorted
  }
  if (n >= 2) last_dt_s_ = filled[n - 1].t_s - filled[n - 2].t_s;
  entries_ = std::move(filled);
  keyframes_ = packets.keyframes;
  has_packets_ = true;
  return true;
}

bool FrameIndex::HasPackets() const {
  std::lock_guard lock(mutex_);
  return has_packets_;
}

std::optional<int64_t> FrameIndex::KeyframeAtOrBefore(int64_t index) const {
  std::lock_guard lock(mutex_);
  if (!has_packets_) return std::nullopt;
  auto it = std::upper_bound(keyframes_.begin(), keyframes_.end(), index);
  if (it == keyframes_.begin()) return std::nullopt;
  return *std::prev(it);
}

std::optional<int64_t> FrameIndex::FindByRawMs(double raw_ms, int64_t min_index) const {
  std::lock_guard lock(mutex_);
  // Linear: even 36000 entries take some microseconds, far below one decode.
  for (size_t i = static_cast<size_t>(std::max<int64_t>(0, min_index)); i < entries_.size(); ++i)
    if (entries_[i].matchable && std::abs(entries_[i].raw_ms - raw_ms) <= kSameMs) return static_cast<int64_t>(i);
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
  // Grown by decoding, the index ends where decoding ended. Filled from the
  // packets it may hold more (a truncated file's last packets need not
  // decode): the decoder's end is the frame count.
  const auto size = static_cast<int64_t>(entries_.size());
  if (has_packets_ ? count <= size : count == size) complete_count_ = count;
}

std::optional<int64_t> FrameIndex::CompleteCount() const {
  std::lock_guard lock(mutex_);
  return complete_count_;
}

}  // namespace egonav::video::detail
