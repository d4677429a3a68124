// VO inspections (vo::InspectPair: keypoints, matches to the keyframe, inlier
// mask) for the video overlays, computed on demand on a background thread and
// kept for the most recent frames. The thread has its own grayscale
// FrameSource at VO resolution, so overlays never stall the viewer.
//
//   InspectionCache inspections(session);
//   if (auto pair = inspections.Get(frame)) draw(pair->features1.keypoints_px ...);
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "core/dataset/session.h"
#include "core/vo/visual_odometry.h"

namespace egonav::ui {

struct Inspection {
  int64_t frame = -1, keyframe = -1;  // source frame indices
  vo::PairInspection pair;            // features0 = keyframe, features1 = frame; VO resolution pixels
  double compute_ms = 0;
};

class InspectionCache {
 public:
  // Copies what it needs from the session (video path, options, camera, keyframes).
  explicit InspectionCache(const dataset::Session& session, size_t capacity = 32);
  ~InspectionCache();
  InspectionCache(const InspectionCache&) = delete;
  InspectionCache& operator=(const InspectionCache&) = delete;

  // The inspection of `frame` if ready; otherwise null and it is queued (latest request first).
  std::shared_ptr<const Inspection> Get(int64_t frame);
  std::shared_ptr<const Inspection> Wait(int64_t frame, double timeout_s);
  std::string LastError() const;
  // Seeks of the worker's video source so far (stepping forward through one
  // keyframe interval needs one).
  int64_t Seeks() const;

 private:
  void Run();
  std::string video_;
  dataset::Session meta_;  // options + camera + per-frame keyframes (no signals needed)
  size_t capacity_;
  mutable std::mutex mu_;
  std::condition_variable wake_, done_;
  int64_t wanted_ = -1;
  std::map<int64_t, std::shared_ptr<const Inspection>> ready_;
  std::deque<int64_t> order_;
  std::string error_;
  int64_t seeks_ = 0;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace egonav::ui
