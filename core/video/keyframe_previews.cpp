#include "core/video/keyframe_previews.h"

#include <algorithm>

#include <opencv2/imgcodecs.hpp>

#include "core/util/error.h"
#include "core/video/av_decoder.h"
#include "core/video/frame_convert.h"
#include "core/video/packet_index.h"
#include "core/video/video_file_source.h"

namespace egonav::video {

namespace {

constexpr int kJpegQuality = 85;  // previews are glimpses: no visible loss at 640 px, ~30 KB

}  // namespace

void KeyframePreviews::SetKeyframes(std::vector<int64_t> keyframes) {
  std::sort(keyframes.begin(), keyframes.end());
  std::lock_guard lock(mutex_);
  keyframes_ = std::move(keyframes);
}

void KeyframePreviews::Add(int64_t frame_index, const cv::Mat& bgr) {
  std::vector<uint8_t> jpeg;
  cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, kJpegQuality});
  std::lock_guard lock(mutex_);
  auto [it, inserted] = jpeg_.try_emplace(frame_index);
  bytes_ += jpeg.size() - (inserted ? 0 : it->second.size());
  it->second = std::move(jpeg);
}

std::map<int64_t, std::vector<uint8_t>>::const_iterator KeyframePreviews::Find(int64_t frame) const {
  auto after = std::upper_bound(keyframes_.begin(), keyframes_.end(), frame);
  if (after == keyframes_.begin()) return jpeg_.end();
  return jpeg_.find(*std::prev(after));
}

std::optional<KeyframePreview> KeyframePreviews::AtOrBefore(int64_t frame) const {
  std::vector<uint8_t> jpeg;
  int64_t key = 0;
  {
    std::lock_guard lock(mutex_);
    auto found = Find(frame);
    if (found == jpeg_.end()) return std::nullopt;
    key = found->first;
    jpeg = found->second;  // decode outside the lock
  }
  return KeyframePreview{key, cv::imdecode(jpeg, cv::IMREAD_COLOR)};
}

std::optional<int64_t> KeyframePreviews::KeyframeAtOrBefore(int64_t frame) const {
  std::lock_guard lock(mutex_);
  auto found = Find(frame);
  return found == jpeg_.end() ? std::nullopt : std::optional<int64_t>(found->first);
}

size_t KeyframePreviews::KeyframeCount() const {
  std::lock_guard lock(mutex_);
  return keyframes_.size();
}

size_t KeyframePreviews::DecodedCount() const {
  std::lock_guard lock(mutex_);
  return jpeg_.size();
}

size_t KeyframePreviews::Bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}

int64_t DecodeKeyframePreviews(const std::filesystem::path& video, int width_px, KeyframePreviews& out,
                               const Progress& progress) {
  std::optional<detail::PacketIndex> packets = detail::ReadPacketIndex(video, progress);
  if (!packets || packets->pts_ms.empty())
    throw Error("video", video.string(), "has no packet timestamps to place keyframe previews by");
  out.SetKeyframes(packets->keyframes);
  const int64_t total = static_cast<int64_t>(packets->keyframes.size());

  detail::AvDecoder decoder(video);
  decoder.DecodeKeyframesOnly(true);
  const int rotation_deg = detail::ClockwiseRotationForMeta(decoder.DisplayRotationDeg());
  const VideoReadOptions convert{.resize_width_px = width_px};
  cv::Mat scaled, raw;
  int64_t stored = 0;
  progress.Update("keyframe previews", 0, total);
  while (decoder.Decode()) {
    // The decoder reports a frame's time by the packet index's formula: equal times are the same frame.
    const double ms = decoder.FrameMs();
    auto it = std::lower_bound(packets->pts_ms.begin(), packets->pts_ms.end(), ms);
    if (it == packets->pts_ms.end() || *it != ms) continue;  // not a frame the index knows: no place for it
    const int64_t index = it - packets->pts_ms.begin();
    const cv::Size delivered =
        detail::DeliveredSize(decoder.FrameWidth(), decoder.FrameHeight(), rotation_deg, width_px);
    const cv::Size before_rotation = detail::SizeBeforeRotation(delivered, rotation_deg);
    cv::Mat image;
    if (before_rotation.width < decoder.FrameWidth()) {
      decoder.ConvertScaledToBgr(scaled, before_rotation);
      image = rotation_deg == 0 ? scaled : detail::ConvertFrame(scaled, rotation_deg, delivered, convert);
    } else {
      decoder.ConvertToBgr(raw);
      image = detail::ConvertFrame(raw, rotation_deg, delivered, convert);
    }
    out.Add(index, image);
    progress.Update("keyframe previews", ++stored, total);
  }
  return stored;
}

}  // namespace egonav::video
