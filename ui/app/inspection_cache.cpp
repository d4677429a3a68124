#include "ui/app/inspection_cache.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/pipeline/process.h"
#include "core/util/error.h"
#include "core/video/frame_source.h"
#include "ui/app/workers.h"

namespace egonav::ui {

InspectionCache::InspectionCache(const dataset::Session& session, size_t capacity, std::function<void()> on_ready,
                                 const std::string& log_unusable)
    : video_(session.source.path), capacity_(capacity), on_ready_(std::move(on_ready)) {
  meta_.camera = session.camera;
  meta_.extractor = session.extractor;
  meta_.matcher = session.matcher;
  meta_.vo = session.vo;
  meta_.frames.reserve(session.frames.size());
  for (const auto& f : session.frames) {
    dataset::FrameRecord r;
    r.index = f.index;
    r.vo.keyframe = f.vo.keyframe;
    meta_.frames.push_back(r);
  }
  OpenFeatureLog(session, log_unusable);
  if (!log_) worker_ = std::thread([this] { Run(); });  // with a log there is nothing to compute
}

void InspectionCache::OpenFeatureLog(const dataset::Session& session, const std::string& log_unusable) {
  if (session.vo_feature_log.empty()) return;
  const std::string& path = session.vo_feature_log;
  try {
    auto reader = std::make_unique<vo::FeatureLogReader>(path);
    const nlohmann::json& f = reader->Footer();
    // A log of another run (the video re-processed with other settings) would draw the wrong points.
    const pipeline::FeatureCounts counts = pipeline::CountFeatures(session);
    if (f.value("camera_width", -1) != session.camera.width || f.value("camera_height", -1) != session.camera.height ||
        f.value("frame_count", int64_t{-1}) != session.source.frame_count ||
        f.value("keypoints_total", int64_t{-1}) != counts.keypoints ||
        f.value("matches_total", int64_t{-1}) != counts.matches ||
        f.value("frame_stride", -1) != std::max(1, session.vo.frame_stride))
      throw Error("feature log", path,
                  "was written by another processing run of the video (its size, frame stride or feature counts differ)");
    // The video replaced since: what VO measured is not what is shown.
    if (!log_unusable.empty())
      throw Error("feature log", path, "was measured on the video as processed; " + session.source.path + " " + log_unusable);
    log_ = std::move(reader);
  } catch (const std::exception& e) {
    log_note_ = std::string(e.what()) + "; recomputing the overlays";
  }
}

void InspectionCache::Keep(int64_t frame, std::shared_ptr<const Inspection> inspection) {
  if (ready_.emplace(frame, std::move(inspection)).second) order_.push_back(frame);
  while (order_.size() > capacity_) {
    ready_.erase(order_.front());
    order_.pop_front();
  }
}

// The measured frame at or before `frame` (a frame skipped by the VO's frame
// stride shows the one before it) with its keyframe's keypoints.
std::shared_ptr<const Inspection> InspectionCache::FromLog(int64_t frame) {
  const int64_t measured = log_->MeasuredAtOrBefore(frame);
  if (measured < 0 || frame - measured >= std::max(1, meta_.vo.frame_stride)) return nullptr;
  std::shared_ptr<const vo::MeasuredPair> keyframe;
  {
    std::lock_guard lock(mu_);
    if (auto it = ready_.find(measured); it != ready_.end()) return it->second;
    keyframe = log_keyframe_;
  }
  // Reading and inflating happen outside the lock (the log reader has its own).
  try {
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<vo::MeasuredPair> m = log_->Read(measured);
    if (!m) return nullptr;
    if (m->keyframe >= 0 && (!keyframe || keyframe->frame != m->keyframe)) {
      std::optional<vo::MeasuredPair> kf = log_->Read(m->keyframe);
      if (!kf) throw Error("feature log", log_->Path().string(), "has no record of keyframe " + std::to_string(m->keyframe));
      keyframe = std::make_shared<const vo::MeasuredPair>(std::move(*kf));
    }
    auto out = std::make_shared<Inspection>();
    out->frame = measured;
    out->keyframe = m->keyframe;
    out->from_log = true;
    if (m->keyframe >= 0) out->pair.features0.keypoints_px = keyframe->keypoints_px;
    out->pair.features1.keypoints_px = std::move(m->keypoints_px);
    out->pair.matches = std::move(m->matches);
    out->pair.inlier = std::move(m->inlier);
    for (const features::Match& match : out->pair.matches)
      if (match.index0 >= static_cast<int>(out->pair.features0.keypoints_px.size()))
        throw Error("feature log", log_->Path().string(), "frame " + std::to_string(measured) + " matches a keypoint its keyframe lacks");
    out->compute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard lock(mu_);
    if (m->keyframe >= 0) log_keyframe_ = keyframe;
    Keep(measured, out);
    error_.clear();
    return out;
  } catch (const std::exception& e) {
    std::lock_guard lock(mu_);
    error_ = e.what();
    return nullptr;
  }
}

InspectionCache::~InspectionCache() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

std::shared_ptr<const Inspection> InspectionCache::Get(int64_t frame, double playback_frames_per_s) {
  if (log_) return FromLog(frame);
  std::lock_guard lock(mu_);
  auto it = ready_.find(frame);
  if (it != ready_.end()) return it->second;
  int64_t target = frame;
  if (playback_frames_per_s > 0) {
    if (working_ > frame) return nullptr;  // playback will reach it
    constexpr int64_t kMaxLead = 60;
    const double lead = std::ceil(recent_compute_ms_ * 1e-3 * playback_frames_per_s) + 1;
    target = frame + std::min<int64_t>(kMaxLead, static_cast<int64_t>(lead));
    auto ahead = ready_.upper_bound(frame);
    if (ahead != ready_.end() && ahead->first <= target) return nullptr;  // already computed ahead
  }
  if (wanted_ != target) {
    wanted_ = target;
    wake_.notify_one();
  }
  return nullptr;
}

std::shared_ptr<const Inspection> InspectionCache::Wait(int64_t frame, double timeout_s) {
  if (log_) return FromLog(frame);
  Get(frame);
  std::unique_lock lock(mu_);
  std::shared_ptr<const Inspection> out;
  done_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
    auto it = ready_.find(frame);
    if (it != ready_.end()) out = it->second;
    return out != nullptr || !error_.empty();
  });
  return out;
}

int64_t InspectionCache::Seeks() const {
  std::lock_guard lock(mu_);
  return seeks_;
}

std::vector<int64_t> InspectionCache::ReadyFrames() const {
  std::lock_guard lock(mu_);
  return {order_.begin(), order_.end()};
}

std::string InspectionCache::LastError() const {
  std::lock_guard lock(mu_);
  return error_;
}

void InspectionCache::Run() {
  LowerThisThreadPriority(10);
  std::unique_ptr<video::FrameSource> source;
  std::unique_ptr<features::FeatureExtractor> extractor;
  std::unique_ptr<features::FeatureMatcher> matcher;
  // Playing or stepping forward stays inside one keyframe interval for many
  // frames: keep the keyframe's features and decode forward from where the
  // source is instead of seeking back to the keyframe for every frame.
  int64_t next_index = -1;  // what source->Next() returns next
  int64_t cached_keyframe = -1;
  features::Features keyframe_features;
  cv::Mat keyframe_gray;  // VO tracks the matches from it (VoOptions::track_refine)
  constexpr int64_t kMaxForwardDecode = 120;
  std::unique_lock lock(mu_);
  while (!stop_) {
    wake_.wait(lock, [&] { return stop_ || (wanted_ >= 0 && !ready_.count(wanted_)); });
    if (stop_) break;
    const int64_t frame = wanted_;
    working_ = frame;
    lock.unlock();
    std::string error;
    auto result = std::make_shared<Inspection>();
    try {
      const auto t0 = std::chrono::steady_clock::now();
      auto pos = meta_.FramePosition(frame);
      int64_t keyframe = pos ? meta_.frames[*pos].vo.keyframe : -1;
      if (keyframe < 0 || keyframe >= frame) keyframe = std::max<int64_t>(0, frame - 1);
      if (!source) {
        video::VideoReadOptions read;
        read.grayscale = true;
        read.resize_width_px = meta_.camera.width;
        source = video::OpenFrameSource(video_, read);
        pipeline::ProcessOptions po;
        po.extractor = meta_.extractor;
        po.matcher = meta_.matcher;
        extractor = pipeline::CreateExtractor(po);
        matcher = pipeline::CreateMatcher(po);
      }
      auto to_camera_size = [&](cv::Mat gray) {
        if (gray.cols != meta_.camera.width || gray.rows != meta_.camera.height)
          cv::resize(gray, gray, cv::Size(meta_.camera.width, meta_.camera.height));
        return gray;
      };
      const bool forward = keyframe == cached_keyframe && next_index >= 0 && frame >= next_index &&
                           frame - next_index <= kMaxForwardDecode;
      if (!forward) {
        cached_keyframe = -1;
        next_index = -1;
        if (source->Seek(keyframe)) next_index = keyframe;
        std::lock_guard counting(mu_);
        ++seeks_;
      }
      cv::Mat gray1;
      while (next_index >= 0 && next_index <= frame) {
        auto f = source->Next();
        if (!f) {
          next_index = -1;
          break;
        }
        next_index = f->index + 1;
        if (f->index == keyframe && cached_keyframe != keyframe) {
          keyframe_gray = to_camera_size(f->image).clone();
          keyframe_features = extractor->Extract(keyframe_gray);
          cached_keyframe = keyframe;
        }
        if (f->index == frame) gray1 = to_camera_size(f->image);
      }
      if (cached_keyframe != keyframe || gray1.empty())
        throw Error("inspect", "frame " + std::to_string(frame), "could not decode the frame pair");
      result->frame = frame;
      result->keyframe = keyframe;
      result->pair = vo::InspectFeatures(meta_.vo, meta_.camera, *matcher, keyframe_features, extractor->Extract(gray1),
                                         keyframe_gray, gray1);
      result->compute_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    } catch (const std::exception& e) {
      error = e.what();
      next_index = cached_keyframe = -1;  // start over with a seek
    }
    lock.lock();
    working_ = -1;
    if (!error.empty()) {
      error_ = error;
      wanted_ = -1;  // do not retry the same failure in a loop
    } else {
      error_.clear();
      recent_compute_ms_ = recent_compute_ms_ > 0 ? 0.7 * recent_compute_ms_ + 0.3 * result->compute_ms : result->compute_ms;
      Keep(frame, result);
    }
    done_.notify_all();
    if (on_ready_ && error.empty()) {
      lock.unlock();
      on_ready_();
      lock.lock();
    }
  }
}

}  // namespace egonav::ui
