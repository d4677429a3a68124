#include "core/vo/visual_odometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "core/geometry/rotation.h"
#include "core/util/error.h"
#include "core/vo/feature_log.h"
#include "core/vo/floor_plane.h"
#include "core/vo/match_refinement.h"
#include "core/vo/speed_chain.h"
#include "core/vo/two_view.h"

namespace egonav::vo {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }
constexpr double kPi = 3.14159265358979323846;

EssentialOptions EssentialOptionsOf(const VoOptions& o, int64_t seed) {
  EssentialOptions e;
  e.method = o.ransac_method;
  e.threshold_px = o.ransac_threshold_px;
  e.confidence = o.ransac_confidence;
  e.refine = o.refine_essential;
  e.distance_thresh = o.recover_pose_distance;
  e.seed = static_cast<int>(seed & 0x7fffffff);
  return e;
}

double MeanFocal(const geometry::CameraIntrinsics& c) { return 0.5 * (c.fx + c.fy); }

// `features1` with its matches tracked to sub-pixel (VoOptions::track_refine);
// nullopt when that is off or an image is missing (features related without one).
std::optional<features::Features> TrackedMatches(const VoOptions& o, const cv::Mat& gray0, const cv::Mat& gray1,
                                                 const features::Features& features0,
                                                 const features::Features& features1,
                                                 const std::vector<features::Match>& matches) {
  if (!o.track_refine || gray0.empty() || gray1.empty() || matches.empty()) return std::nullopt;
  return WithTrackedMatches(gray0, gray1, features0, features1, matches,
                            {o.track_refine_window_px, o.track_refine_max_shift_px});
}

// A frame inside the open keyframe interval.
struct PendingFrame {
  int64_t index = 0;
  double t_s = 0;
  Eigen::Matrix3d kf_from_cur = Eigen::Matrix3d::Identity();  // rotation of this camera in the keyframe's frame
  FrameDiagnostics diagnostics;
  double transverse_parallax_px = 0;  // set on the frame that closes an interval with E
  bool is_start = false;  // the first frame of the video: no previous frame
};

// A keyframe interval with a parallax rate, for the scale chain (speed_chain.h).
struct RatedInterval {
  size_t first = 0, count = 0;  // its frames in VisualOdometry::Impl::done
  IntervalSpeedEvidence evidence;
};

constexpr double kNoRange = std::numeric_limits<double>::quiet_NaN();

// Per keypoint of a keyframe: its inverse range in the keyframe's camera, in
// baselines of the last rated interval (whose length is `interval_s`); NaN
// where unknown. Empty: the keyframe starts a chain.
struct KeyframeRanges {
  std::vector<double> inverse_range;
  double interval_s = 0;
};

// A frame that frame_stride skipped, waiting for the next measured frame.
struct SkippedFrame {
  int64_t index = 0;
  double t_s = 0;
};

}  // namespace

struct VisualOdometry::Impl {
  VoOptions options;
  geometry::CameraIntrinsics camera;
  features::FeatureExtractor& extractor;
  features::FeatureMatcher& matcher;
  Timings timings;
  std::vector<VoFrame> done;
  MeasurementObserver observer;

  bool has_keyframe = false;
  features::Features kf_features;
  int64_t kf_index = -1;
  double kf_t_s = 0;
  Eigen::Matrix3d world_R_kf = Eigen::Matrix3d::Identity();
  bool interval_high_parallax = false;  // the last frame had parallax but no usable E
  std::vector<PendingFrame> pending;
  std::vector<SkippedFrame> skipped;
  cv::Mat last_skipped_gray;   // the newest skipped frame's image: measured by Finish if the video ends on it
  // The features of the open interval's last measured frame (pending.back()
  // when that is measured): Finish relates them to the keyframe once more, as
  // at a gap end, when the video ends inside an interval.
  std::optional<features::Features> last_pending_features;
  // Images the tracking refinement (VoOptions::track_refine) reads: the
  // frame being related, the keyframe's, and last_pending_features' frame.
  cv::Mat current_gray, kf_gray, last_pending_gray;
  int64_t frames_since_measured = 0;

  bool any_frame = false;
  Eigen::Isometry3d last_world_from_cam = Eigen::Isometry3d::Identity();
  double last_t_s = 0;
  std::optional<Eigen::Vector3d> prior_direction_world;  // of the last interval with a translation
  double prior_t_s = 0;

  // Scale chain: the keyframe's ranges (none at the start of a chain) and
  // the intervals rated so far, fused at Finish().
  KeyframeRanges kf_ranges;
  std::vector<RatedInterval> rated;

  Impl(const VoOptions& o, const geometry::CameraIntrinsics& cam, features::FeatureExtractor& e,
       features::FeatureMatcher& m)
      : options(o), camera(cam), extractor(e), matcher(m) {}

  // Reports what was measured at `index` (before its features move into the keyframe).
  void Observe(int64_t index, const std::vector<cv::Point2f>& keypoints_px, const std::vector<features::Match>& matches,
               const std::vector<uint8_t>& inlier, bool essential) const {
    if (!observer) return;
    MeasuredPair m;
    m.frame = index;
    m.keyframe = has_keyframe ? kf_index : -1;
    m.keypoints_px = keypoints_px;
    m.matches = matches;
    m.inlier = inlier;
    m.essential = essential;
    observer(m);
  }

  void Emit(VoFrame frame) {
    last_world_from_cam = frame.world_from_cam;
    last_t_s = frame.t_s;
    done.push_back(std::move(frame));
  }

  void SetKeyframe(int64_t index, double t_s, features::Features features) {
    kf_features = std::move(features);
    kf_gray = current_gray.clone();
    kf_index = index;
    kf_t_s = t_s;
    world_R_kf = last_world_from_cam.rotation();
    has_keyframe = true;
    interval_high_parallax = false;
    kf_ranges = {};
  }

  // The keyframe's inverse ranges per correspondence of `matches` (NaN where unknown).
  std::vector<double> KeyframeRangesOf(const std::vector<features::Match>& matches) const {
    std::vector<double> u(matches.size(), kNoRange);
    if (!kf_ranges.inverse_range.empty())
      for (size_t i = 0; i < matches.size(); ++i) u[i] = kf_ranges.inverse_range[matches[i].index0];
    return u;
  }

  // The current frame's motion from the keyframe, fitted to the keyframe's
  // ranges (T in the baselines of the last rated interval); nullopt without
  // enough of them.
  std::optional<ScaledMotionFit> FitToKeyframeRanges(const Correspondences& c, const std::vector<double>& ranges,
                                                     const Eigen::Matrix3d& R_init) const {
    if (!options.speed_chain || kf_ranges.inverse_range.empty()) return std::nullopt;
    ScaledMotionFit fit = FitScaledMotion(c, ranges, R_init, MeanFocal(camera), options.speed_chain_threshold_px,
                                          options.speed_chain_min_points);
    if (!fit.valid) return std::nullopt;
    return fit;
  }

  // The keyframe's ranges moved into the current camera (`fit`'s motion), in
  // the same baseline, per keypoint of the current frame (`keypoints` of them).
  static std::vector<double> MovedRanges(const ScaledMotionFit& fit, const Correspondences& c,
                                         const std::vector<features::Match>& matches,
                                         const std::vector<double>& ranges, size_t keypoints) {
    std::vector<double> moved(keypoints, kNoRange);
    for (size_t i = 0; i < matches.size(); ++i) {
      if (!fit.inlier[i]) continue;
      // X = b0 / u in the keyframe; in the current camera R X + T = (R b0 + u T) / u.
      const double u = std::max(0.0, ranges[i]);
      moved[matches[i].index1] = u / (fit.R1_from_0 * c.bearing0[i] + u * fit.T1_from_0).norm();
    }
    return moved;
  }

  // Adds the skipped frames before a measured frame whose rotation in the
  // keyframe's frame is `kf_from_cur` to the open interval, their rotations
  // slerped by time between the last measured frame's and this one. Skipped
  // frames only ever enter right before a measured one, so the last pending
  // frame is measured; with none pending it is the keyframe itself.
  void AddSkippedToInterval(const Eigen::Matrix3d& kf_from_cur, double t_s) {
    const bool after_keyframe = pending.empty();
    const Eigen::Quaterniond qa(after_keyframe ? Eigen::Matrix3d::Identity() : pending.back().kf_from_cur);
    const Eigen::Quaterniond qb(kf_from_cur);
    const double t_a = after_keyframe ? kf_t_s : pending.back().t_s;
    for (const SkippedFrame& s : skipped) {
      const double span = t_s - t_a;
      const double alpha = span > 0 ? (s.t_s - t_a) / span : 1.0;
      PendingFrame p;
      p.index = s.index;
      p.t_s = s.t_s;
      p.kf_from_cur = qa.slerp(alpha, qb).toRotationMatrix();
      p.diagnostics.keyframe = kf_index;
      p.diagnostics.measured = false;
      pending.push_back(p);
    }
    skipped.clear();
  }

  // Skipped frames that no measurement brackets (before a failure): failed, never invented.
  void FailSkipped() {
    for (const SkippedFrame& s : skipped) {
      FrameDiagnostics d;
      d.measured = false;
      EmitFailed(s.index, s.t_s, d);
    }
    skipped.clear();
  }

  void AddPending(PendingFrame p) {
    AddSkippedToInterval(p.kf_from_cur, p.t_s);
    pending.push_back(std::move(p));
  }

  // Finalises the open interval: every pending frame gets `status`, its
  // rotation from the previous frame and, with `direction_kf`, the interval's
  // translation direction in its previous camera's frame.
  void CloseInterval(FrameStatus status, const std::optional<Eigen::Vector3d>& direction_kf) {
    // Speed proxy of the interval: the transverse parallax of its closing frame over its length.
    double parallax_rate_px_s = 0;
    if (direction_kf && !pending.empty() && pending.back().t_s > kf_t_s)
      parallax_rate_px_s = pending.back().transverse_parallax_px / (pending.back().t_s - kf_t_s);
    Eigen::Matrix3d kf_from_prev = Eigen::Matrix3d::Identity();
    for (const PendingFrame& p : pending) {
      VoFrame f;
      f.index = p.index;
      f.t_s = p.t_s;
      f.diagnostics = p.diagnostics;
      f.diagnostics.status = status;
      geometry::RelativeMotion& m = f.motion;
      m.t_s = p.t_s;
      m.rotation_valid = true;
      // Pure rotation: the interval never built up parallax, so the translation
      // is zero to within what VO resolves; say so rather than leave it unknown.
      m.stationary = status == FrameStatus::kStationary || status == FrameStatus::kPureRotation;
      f.world_from_cam = last_world_from_cam;
      if (!p.is_start) {
        m.dt_s = p.t_s - last_t_s;
        m.prev_R_curr = kf_from_prev.transpose() * p.kf_from_cur;
        f.world_from_cam.linear() = world_R_kf * p.kf_from_cur;
        if (direction_kf) {
          m.direction_in_prev = kf_from_prev.transpose() * *direction_kf;
          m.translation_valid = true;
          m.parallax_rate_px_s = parallax_rate_px_s;
          f.world_from_cam.translation() += world_R_kf * *direction_kf * m.dt_s;
        }
      }
      kf_from_prev = p.kf_from_cur;
      Emit(std::move(f));
    }
    pending.clear();
  }

  void EmitFailed(int64_t index, double t_s, FrameDiagnostics diagnostics) {
    VoFrame f;
    f.index = index;
    f.t_s = t_s;
    diagnostics.status = FrameStatus::kFailed;
    f.diagnostics = diagnostics;
    f.motion.t_s = t_s;
    f.motion.dt_s = any_frame ? t_s - last_t_s : 0;
    f.world_from_cam = last_world_from_cam;  // nothing measured: hold the pose
    Emit(std::move(f));
  }

  // Too few matches or inliers: nothing is invented; the interval so far keeps
  // its rotations, and this frame restarts the keyframe if it can.
  void Fail(int64_t index, double t_s, features::Features features, FrameDiagnostics diagnostics) {
    CloseInterval(FrameStatus::kLowParallax, std::nullopt);
    FailSkipped();
    EmitFailed(index, t_s, diagnostics);
    if (static_cast<int>(features.size()) >= options.min_matches)
      SetKeyframe(index, t_s, std::move(features));
    else
      has_keyframe = false;
  }

  // Whether an interval whose median parallax looks static moved the edges of
  // the view as a step along the line of sight does, without turning much
  // (VoOptions::static_parallax_tail_px).
  bool EdgesMoved(const Correspondences& c, const Eigen::Matrix3d& R1_from_0) const {
    constexpr double kEdgeQuantile = 0.9;
    return options.static_parallax_tail_px > 0 &&
           geometry::RotationAngle(R1_from_0) * 180 / kPi < options.static_parallax_tail_max_rotation_deg &&
           DerotatedParallaxPx(c, camera, R1_from_0, kEdgeQuantile) >= options.static_parallax_tail_px;
  }

  // The interval's translation direction in the keyframe's frame, or nullopt
  // when E does not determine it (few inliers, ambiguous forward/backward sign).
  std::optional<Eigen::Vector3d> AcceptDirection(const EssentialFit& e, double t_s) const {
    if (!e.valid || e.inliers < options.min_inliers || e.cheiral < options.min_inliers) return std::nullopt;
    double support = e.SignSupport();
    if (support < options.min_sign_support) return std::nullopt;
    // Position of the current camera in the keyframe's frame: -R^T t.
    Eigen::Vector3d d = -(e.R1_from_0.transpose() * e.t1_from_0).normalized();
    if (prior_direction_world && support < options.sign_prior_support &&
        t_s - prior_t_s < 2 * options.max_keyframe_gap_s &&
        geometry::AngleBetween(world_R_kf * d, *prior_direction_world) > kPi / 2)
      d = -d;
    return d;
  }

  // The interval's speed in camera heights per second, from the floor under
  // its closing camera (floor_plane.h), added to its evidence when found.
  // `u1`: inverse ranges in the closing camera, in this interval's baseline.
  void AddFloorSpeed(const Correspondences& c, const std::vector<double>& u1, double interval_s,
                     IntervalSpeedEvidence& evidence) const {
    // Points in the lower part of the view, where the floor is (and fewer walls).
    constexpr double kBelowAxis = 0.05;
    std::vector<Eigen::Vector3d> points;
    for (size_t i = 0; i < u1.size(); ++i)
      if (u1[i] > 0 && c.bearing1[i].y() > kBelowAxis) points.push_back(c.bearing1[i] / u1[i]);
    FloorOptions floor;
    floor.min_points = options.speed_floor_min_points;
    const FloorFit fit = FitFloor(points, floor);
    if (!fit.valid) return;
    evidence.has_floor_speed = true;
    evidence.log_floor_speed = -std::log(fit.height) - std::log(interval_s);  // baselines of 1 over heights of h
    evidence.log_floor_speed_sigma = options.speed_floor_sigma;
  }

  // The speed evidence (speed_chain on) of an interval closing now with parallax rate `rate_px_s`:
  // linked to the last rated interval when its motion fits the keyframe's ranges.
  RatedInterval RateInterval(const Correspondences& c, const std::vector<features::Match>& matches,
                             const Eigen::Matrix3d& R_init, double rate_px_s, double interval_s, bool slow) const {
    RatedInterval r;
    r.evidence.log_rate = std::log(rate_px_s);
    r.evidence.log_rate_sigma = slow ? options.speed_chain_slow_rate_sigma : options.speed_chain_rate_sigma;
    if (auto fit = FitToKeyframeRanges(c, KeyframeRangesOf(matches), R_init)) {
      // |T| is this baseline over the last rated one; speeds divide by the intervals' lengths.
      r.evidence.linked = true;
      r.evidence.log_step = std::log(fit->T1_from_0.norm()) - std::log(interval_s) + std::log(kf_ranges.interval_s);
      r.evidence.log_step_sigma = std::max(options.speed_chain_min_link_sigma,
                                           options.speed_chain_link_sigma_gain * fit->log_norm_sigma);
    }
    return r;
  }

  // Replaces each rated interval's parallax rate by its fused speed (speed_chain.h).
  void FuseRates() {
    if (rated.empty()) return;  // also when the chain is off: nothing is rated
    std::vector<IntervalSpeedEvidence> evidence;
    for (const RatedInterval& r : rated) evidence.push_back(r.evidence);
    const std::vector<double> log_speed = FuseIntervalSpeeds(evidence);
    for (size_t k = 0; k < rated.size(); ++k)
      for (size_t i = rated[k].first; i < rated[k].first + rated[k].count; ++i)
        if (done[i].motion.translation_valid) done[i].motion.parallax_rate_px_s = std::exp(log_speed[k]);
    rated.clear();  // indices into `done`, which Finish() hands over
  }

  void AddFrame(int64_t index, double t_s, const cv::Mat& gray) {
    if (!gray.empty() && (gray.cols != camera.width || gray.rows != camera.height || gray.type() != CV_8UC1))
      throw Error("vo", "frame " + std::to_string(index),
                  "expected an 8-bit grey image of " + std::to_string(camera.width) + "x" +
                      std::to_string(camera.height) + ", got " + std::to_string(gray.cols) + "x" +
                      std::to_string(gray.rows) + " with " + std::to_string(gray.channels()) + " channel(s)");
    ++timings.frames;
    if (has_keyframe && ++frames_since_measured < std::max(1, options.frame_stride)) {
      skipped.push_back({index, t_s});
      gray.copyTo(last_skipped_gray);
      return;
    }
    frames_since_measured = 0;
    last_skipped_gray.release();
    Measure(index, t_s, gray);
  }

  // The video ended on skipped frames: measure the newest so that they are
  // bracketed (Measure adds them to the interval or fails them).
  void MeasureTrailingSkipped() {
    if (skipped.empty()) return;
    const SkippedFrame last = skipped.back();
    skipped.pop_back();
    Measure(last.index, last.t_s, std::move(last_skipped_gray));
  }

  void Measure(int64_t index, double t_s, const cv::Mat& gray) {
    auto start = Clock::now();
    features::Features f = gray.empty() ? features::Features{} : extractor.Extract(gray);
    timings.extract_s += Since(start);
    last_pending_features.reset();
    current_gray = gray;
    Relate(index, t_s, std::move(f), false);
  }

  // The video ended inside a keyframe interval that has run at least half of
  // max_keyframe_gap_s: its last measured frame is related to the keyframe
  // again as at a gap end, so that a camera which stands still or turns on
  // the spot to the end is called so, instead of leaving the interval
  // low_parallax (its speed and yaw then held from the walk before). E is not
  // tried on a slow end: on simulated walks its direction, from a walker
  // slowing down, turned a stop into a turn (the make-demo walk 92.5 -> 91.2 %).
  // Shorter intervals say too little either way and stay low_parallax.
  void RelateLastPendingAsGapEnd() {
    if (!last_pending_features || pending.empty() || !pending.back().diagnostics.measured) return;
    const PendingFrame last = pending.back();
    if (last.t_s - kf_t_s < 0.5 * options.max_keyframe_gap_s) return;
    pending.pop_back();
    features::Features f = std::move(*last_pending_features);
    last_pending_features.reset();
    current_gray = last_pending_gray;
    Relate(last.index, last.t_s, std::move(f), true);
  }

  // Relates a measured frame's features to the keyframe and closes the
  // interval when they say enough. `video_end`: the video ends at this frame,
  // which Measure has already related once (and the observer has seen); it
  // is classified as at a gap end, without a slow E, with the static parallax
  // threshold scaled to the interval's share of the gap (the threshold is a
  // rate of image motion), and is not reported to the observer again.
  void Relate(int64_t index, double t_s, features::Features f, bool video_end) {
    auto start = Clock::now();
    // Set when tracking moved f's matched keypoints: the observer (the
    // feature log the viewers draw) gets the keypoints as detected.
    std::vector<cv::Point2f> detected_px;
    const auto observe = [&](const std::vector<features::Match>& matches, const std::vector<uint8_t>& inlier,
                             bool essential) {
      if (!video_end) Observe(index, detected_px.empty() ? f.keypoints_px : detected_px, matches, inlier, essential);
    };
    FrameDiagnostics diag;
    diag.keypoints = static_cast<int>(f.size());

    if (!has_keyframe) {
      observe({}, {}, false);
      bool usable = diag.keypoints >= options.min_matches;
      if (usable && !any_frame) {
        PendingFrame p;
        p.index = index;
        p.t_s = t_s;
        p.diagnostics = diag;
        p.diagnostics.keyframe = index;
        p.is_start = true;
        pending.push_back(p);
      } else {
        EmitFailed(index, t_s, diag);  // no keyframe to relate this frame to
      }
      any_frame = true;
      if (usable) SetKeyframe(index, t_s, std::move(f));
      return;
    }
    any_frame = true;

    start = Clock::now();
    std::vector<features::Match> matches = matcher.MatchFeatures(kf_features, f);
    timings.match_s += Since(start);
    diag.matches = static_cast<int>(matches.size());
    diag.keyframe = kf_index;
    if (diag.matches < options.min_matches) {
      observe(matches, {}, false);
      return Fail(index, t_s, std::move(f), diag);
    }

    start = Clock::now();
    // The geometry, and this frame as the next keyframe, use the tracked
    // positions: a point tracked on from a keyframe stays consistent with the
    // range the interval before gave it (the scale chain's links). Measured on
    // the 14 hand-held walks, tracking from the keyframe's detected positions
    // instead gave as good directions but labels 90.4 % (91.3 here).
    if (std::optional<features::Features> tracked =
            TrackedMatches(options, kf_gray, current_gray, kf_features, f, matches)) {
      detected_px = std::move(f.keypoints_px);
      f.keypoints_px = std::move(tracked->keypoints_px);
    }
    Correspondences c = MakeCorrespondences(camera, camera, kf_features, f, matches);
    RotationFit rot = FitRotation(c, camera, options.rotation_threshold_px, options.ransac_confidence,
                                  options.min_inliers, static_cast<uint64_t>(index));
    diag.inliers = rot.inliers;
    diag.inlier_ratio = static_cast<double>(rot.inliers) / diag.matches;
    if (!rot.valid) {
      timings.geometry_s += Since(start);
      observe(matches, rot.inlier, false);
      return Fail(index, t_s, std::move(f), diag);
    }
    diag.parallax_px = DerotatedParallaxPx(c, camera, rot.R1_from_0);
    PendingFrame p;
    p.index = index;
    p.t_s = t_s;
    p.kf_from_cur = rot.R1_from_0.transpose();
    p.diagnostics = diag;

    // Closes the interval with E's direction when E determines one.
    auto try_essential = [&](bool slow) {
      EssentialFit e = FitEssential(c, MeanFocal(camera), EssentialOptionsOf(options, index));
      auto direction = AcceptDirection(e, t_s);
      if (!direction) return false;
      p.kf_from_cur = e.R1_from_0.transpose();
      p.transverse_parallax_px = TransverseParallaxPx(c, MeanFocal(camera), e.R1_from_0, e.t1_from_0, e.inlier,
                                                      options.speed_proxy_min_angle_deg * kPi / 180);
      p.diagnostics.inliers = e.inliers;
      p.diagnostics.inlier_ratio = static_cast<double>(e.inliers) / diag.matches;
      observe(matches, e.inlier, true);
      AddPending(p);
      prior_direction_world = world_R_kf * *direction;
      prior_t_s = t_s;
      const double interval_s = t_s - kf_t_s;
      std::optional<RatedInterval> rated_interval;
      if (options.speed_chain && p.transverse_parallax_px > 0 && interval_s > 0)
        rated_interval = RateInterval(c, matches, e.R1_from_0, p.transverse_parallax_px / interval_s, interval_s, slow);
      const size_t first = done.size();
      CloseInterval(FrameStatus::kOk, direction);
      // This interval's own triangulation gives the new keyframe its ranges, in this interval's baseline.
      KeyframeRanges ranges;
      if (rated_interval) {
        ranges.inverse_range.assign(f.size(), kNoRange);
        ranges.interval_s = interval_s;
        const std::vector<double> u1 = InverseRanges(c, e.R1_from_0, e.t1_from_0, e.inlier,
                                                     options.speed_chain_structure_min_angle_deg * kPi / 180, 1);
        for (size_t i = 0; i < matches.size(); ++i) ranges.inverse_range[matches[i].index1] = u1[i];
        if (options.speed_floor) AddFloorSpeed(c, u1, interval_s, rated_interval->evidence);
      }
      SetKeyframe(index, t_s, std::move(f));
      kf_ranges = std::move(ranges);
      if (rated_interval) {
        rated_interval->first = first;
        rated_interval->count = done.size() - first;
        rated.push_back(*rated_interval);
      }
      timings.geometry_s += Since(start);
      return true;
    };
    interval_high_parallax = diag.parallax_px >= options.min_parallax_px;
    if (interval_high_parallax && !video_end && try_essential(false)) return;  // tried when first measured
    const bool gap_end = video_end || t_s - kf_t_s >= options.max_keyframe_gap_s;
    const double gap_share = video_end ? std::min(1.0, (t_s - kf_t_s) / options.max_keyframe_gap_s) : 1.0;
    // A slow walk may not reach min_parallax_px within the gap, but parallax
    // above what a camera that does not translate shows (noise) is still a
    // translation: try E on it rather than call the interval pure rotation.
    // So is a step along the line of sight, which moves the edges of the view
    // but not its middle; when E finds no direction in it, the median's
    // status below stands.
    const bool some_parallax = diag.parallax_px >= gap_share * options.static_parallax_px;
    if (gap_end && !video_end && !interval_high_parallax && (some_parallax || EdgesMoved(c, rot.R1_from_0)) &&
        try_essential(true))
      return;
    observe(matches, rot.inlier, false);
    AddPending(p);
    if (gap_end) {
      double turned_deg = geometry::RotationAngle(p.kf_from_cur) * 180 / kPi;
      FrameStatus status = interval_high_parallax || some_parallax      ? FrameStatus::kLowParallax
                           : turned_deg > options.pure_rotation_min_deg ? FrameStatus::kPureRotation
                                                                         : FrameStatus::kStationary;
      CloseInterval(status, std::nullopt);
      // Without a direction the interval is not rated, but its points keep
      // their ranges through whatever the camera did: carried to the new
      // keyframe, in the same baseline, the chain bridges stops and turns.
      KeyframeRanges carried;
      const std::vector<double> ranges = KeyframeRangesOf(matches);
      if (auto fit = FitToKeyframeRanges(c, ranges, rot.R1_from_0))
        carried = {MovedRanges(*fit, c, matches, ranges, f.size()), kf_ranges.interval_s};
      SetKeyframe(index, t_s, std::move(f));
      kf_ranges = std::move(carried);
    } else {
      last_pending_features = std::move(f);
      last_pending_gray = current_gray.clone();
    }
    timings.geometry_s += Since(start);
  }
};

VisualOdometry::VisualOdometry(const VoOptions& options, const geometry::CameraIntrinsics& camera,
                               features::FeatureExtractor& extractor, features::FeatureMatcher& matcher)
    : impl_(std::make_unique<Impl>(options, camera, extractor, matcher)) {
  options.Check();
  camera.Check("vo camera");
}

VisualOdometry::~VisualOdometry() = default;

void VisualOdometry::SetMeasurementObserver(MeasurementObserver observer) { impl_->observer = std::move(observer); }

void VisualOdometry::AddFrame(int64_t index, double t_s, const cv::Mat& gray) { impl_->AddFrame(index, t_s, gray); }

size_t VisualOdometry::FinalizedCount() const { return impl_->done.size(); }

const VisualOdometry::Timings& VisualOdometry::GetTimings() const { return impl_->timings; }

std::vector<VoFrame> VisualOdometry::Finish() {
  impl_->MeasureTrailingSkipped();
  impl_->RelateLastPendingAsGapEnd();
  impl_->CloseInterval(FrameStatus::kLowParallax, std::nullopt);
  impl_->has_keyframe = false;
  impl_->FuseRates();
  return std::move(impl_->done);
}

PairInspection InspectPair(const VoOptions& options, const geometry::CameraIntrinsics& camera,
                           features::FeatureExtractor& extractor, features::FeatureMatcher& matcher,
                           const cv::Mat& gray0, const cv::Mat& gray1) {
  options.Check();
  return InspectFeatures(options, camera, matcher, gray0.empty() ? features::Features{} : extractor.Extract(gray0),
                         gray1.empty() ? features::Features{} : extractor.Extract(gray1), gray0, gray1);
}

PairInspection InspectFeatures(const VoOptions& options, const geometry::CameraIntrinsics& camera,
                               features::FeatureMatcher& matcher, features::Features features0,
                               features::Features features1, const cv::Mat& gray0, const cv::Mat& gray1) {
  PairInspection out;
  out.features0 = std::move(features0);
  out.features1 = std::move(features1);
  out.matches = matcher.MatchFeatures(out.features0, out.features1);
  out.inlier.assign(out.matches.size(), 0);
  if (static_cast<int>(out.matches.size()) < options.min_matches) return out;
  const std::optional<features::Features> tracked =
      TrackedMatches(options, gray0, gray1, out.features0, out.features1, out.matches);
  Correspondences c = MakeCorrespondences(camera, camera, out.features0, tracked ? *tracked : out.features1, out.matches);
  RotationFit rot = FitRotation(c, camera, options.rotation_threshold_px, options.ransac_confidence,
                                options.min_inliers, 0);
  if (!rot.valid) return out;
  out.parallax_px = DerotatedParallaxPx(c, camera, rot.R1_from_0);
  out.R1_from_0 = rot.R1_from_0;
  out.inlier = rot.inlier;
  out.status = FrameStatus::kLowParallax;
  if (out.parallax_px < options.min_parallax_px) return out;
  EssentialFit e = FitEssential(c, MeanFocal(camera), EssentialOptionsOf(options, 0));
  if (!e.valid || e.inliers < options.min_inliers || e.cheiral < options.min_inliers ||
      e.SignSupport() < options.min_sign_support)
    return out;
  out.R1_from_0 = e.R1_from_0;
  out.t1_from_0 = e.t1_from_0;
  out.inlier = e.inlier;
  out.status = FrameStatus::kOk;
  return out;
}

}  // namespace egonav::vo
