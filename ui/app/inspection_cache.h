// VO inspections (keypoints, matches to the keyframe, inlier mask) for the
// video overlays. A session with a VO feature log (core/vo/feature_log.h) is
// read from it: exactly what VO measured, for every frame, in well under a
// millisecond, so the overlays follow playback at any speed (a frame VO
// skipped by its frame stride shows the measured frame before it). Without
// one (an older session, a log that is missing or does not match), they are
// recomputed with vo::InspectFeatures on demand on a background thread with
// its own grayscale FrameSource at VO resolution, so overlays never stall the
// viewer, and kept for the most recent frames.
//
//   InspectionCache inspections(session);
//   if (auto pair = inspections.Get(frame)) draw(pair->features1.keypoints_px ...);
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/dataset/session.h"
#include "core/vo/feature_log.h"
#include "core/vo/visual_odometry.h"

namespace egonav::ui {

struct Inspection {
  int64_t frame = -1, keyframe = -1;  // source frame indices (frame: the measured one)
  vo::PairInspection pair;            // features0 = keyframe, features1 = frame; VO resolution pixels
  double compute_ms = 0;
  bool from_log = false;  // read from the session's feature log (else recomputed)
};

class InspectionCache {
 public:
  // Copies what it needs from the session (video path, options, camera, keyframes).
  // `on_ready` is called on the worker thread after each finished inspection.
  // `log_unusable`: why the session's feature log must not be drawn though it
  // matches the session (the file at the video's path is another video, as
  // AppState::OpenVideo finds), or "".
  explicit InspectionCache(const dataset::Session& session, size_t capacity = 32,
                           std::function<void()> on_ready = {}, const std::string& log_unusable = "");
  ~InspectionCache();
  InspectionCache(const InspectionCache&) = delete;
  InspectionCache& operator=(const InspectionCache&) = delete;

  // The inspection of `frame` if ready; otherwise null and it is queued (latest request first).
  // While playing at `playback_frames_per_s` (> 0), a missing frame queues
  // the frame playback will have reached when the inspection is done (from
  // the recent compute times), unless the worker is on such a frame already:
  // chasing the displayed frame would never catch up.
  std::shared_ptr<const Inspection> Get(int64_t frame, double playback_frames_per_s = 0);
  std::shared_ptr<const Inspection> Wait(int64_t frame, double timeout_s);
  std::string LastError() const;
  // True when inspections come from the session's feature log; otherwise
  // FeatureLogNote() says why not ("" when the session names none).
  bool FromFeatureLog() const { return log_ != nullptr; }
  const std::string& FeatureLogNote() const { return log_note_; }
  // Frames whose inspections are kept, oldest first.
  std::vector<int64_t> ReadyFrames() const;
  // Seeks of the worker's video source so far (stepping forward through one
  // keyframe interval needs one).
  int64_t Seeks() const;

 private:
  void Run();
  void OpenFeatureLog(const dataset::Session& session, const std::string& log_unusable);
  std::shared_ptr<const Inspection> FromLog(int64_t frame);
  void Keep(int64_t frame, std::shared_ptr<const Inspection> inspection);  // under mu_
  std::string video_;
  std::unique_ptr<vo::FeatureLogReader> log_;
  std::string log_note_;
  std::shared_ptr<const vo::MeasuredPair> log_keyframe_;  // the last keyframe read, reused over its interval
  dataset::Session meta_;  // options + camera + per-frame keyframes (no signals needed)
  size_t capacity_;
  std::function<void()> on_ready_;
  mutable std::mutex mu_;
  std::condition_variable wake_, done_;
  int64_t wanted_ = -1;
  int64_t working_ = -1;           // frame being computed, -1 when idle
  double recent_compute_ms_ = 0;   // moving average of Inspection::compute_ms
  std::map<int64_t, std::shared_ptr<const Inspection>> ready_;
  std::deque<int64_t> order_;
  std::string error_;
  int64_t seeks_ = 0;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace egonav::ui
