// Keyframe previews: small pictures of a video's keyframes, decoded without
// the frames between them (libavcodec's skip_frame = AVDISCARD_NONKEY). A
// 10-minute 1080p60 walk has 750 keyframes, decoded in about 16 s on two
// cores, while its scrub proxy takes minutes; until the proxy exists, a seek
// can show at once the preview of the last keyframe at or before its target
// (at most one keyframe interval earlier: a second in phone video) and the
// exact frame when that is decoded.
//
// Previews are kept as JPEG (about 30 KB each at 640 px), so a long video's
// previews cost tens of megabytes, not the ~500 MB of raw pictures.
//
//   auto previews = std::make_shared<KeyframePreviews>();
//   std::thread t([&] { DecodeKeyframePreviews("walk.mp4", 640, *previews, {}); });
//   if (auto p = previews->AtOrBefore(1234)) show(p->image);   // any thread, any time
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "core/util/progress.h"

namespace egonav::video {

struct KeyframePreview {
  int64_t frame_index = 0;  // the keyframe's frame number (presentation order, from 0)
  cv::Mat image;            // BGR, the delivered orientation (display rotation applied)
};

// Thread-safe: one thread adds, any number read.
class KeyframePreviews {
 public:
  // Sets the frame numbers of the video's keyframes (ascending), known from
  // its packets before any is decoded: AtOrBefore answers only for the true
  // last keyframe at or before a frame, never an earlier one decoded so far.
  void SetKeyframes(std::vector<int64_t> keyframes);
  // Stores `bgr` as the preview of keyframe `frame_index` (JPEG-encoded).
  void Add(int64_t frame_index, const cv::Mat& bgr);

  // The preview of the last keyframe at or before `frame`, once decoded.
  std::optional<KeyframePreview> AtOrBefore(int64_t frame) const;
  // That keyframe's number alone (no JPEG decoding), once its preview is there.
  std::optional<int64_t> KeyframeAtOrBefore(int64_t frame) const;
  size_t KeyframeCount() const;  // keyframes in the video (0 until SetKeyframes)
  size_t DecodedCount() const;   // previews stored
  size_t Bytes() const;          // JPEG bytes held

 private:
  // The last keyframe at or before `frame`, if its preview is stored; requires mutex_.
  std::map<int64_t, std::vector<uint8_t>>::const_iterator Find(int64_t frame) const;

  mutable std::mutex mutex_;
  std::vector<int64_t> keyframes_;
  std::map<int64_t, std::vector<uint8_t>> jpeg_;
  size_t bytes_ = 0;
};

// Decodes every keyframe of `video`, `width_px` wide (height keeping the
// aspect ratio; 0 = native), into `out` as each comes, so that readers see
// the first ones at once. Reports "keyframe previews" progress (keyframes);
// throws Cancelled when cancelled, and Error naming the file when it cannot
// be decoded or its packets carry no timestamps to place keyframes by.
// Returns the number of previews stored.
int64_t DecodeKeyframePreviews(const std::filesystem::path& video, int width_px, KeyframePreviews& out,
                               const Progress& progress);

}  // namespace egonav::video
