// Monocular visual odometry over a frame stream (SPEC §2).
//
// Consecutive 60 fps frames have too little baseline for a translation
// direction, so every frame is matched against the current keyframe: the
// rotation is always estimated (rotation-only fit), and the translation
// direction only once the derotated parallax to the keyframe is large enough
// (essential matrix + recoverPose); then the frame becomes the next keyframe.
// A keyframe interval that never reaches the parallax threshold within
// `max_keyframe_gap_s` is tried with E at its last frame when its parallax is
// above `static_parallax_px` (a slow walk) or, at its edges,
// `static_parallax_tail_px` (a step along the line of sight), and is labelled
// pure rotation or stationary only when E then finds no direction (instead of
// inventing a translation). A video that ends inside an interval of at least
// half that gap is classified the same way at its last measured frame (the
// static threshold scaled to the interval's length, E not tried again), so a
// stand or a turn on the spot that lasts to the end is called so; a shorter
// tail stays low_parallax.
// Poses are chained from the per-frame motions; the
// trajectory has no metric scale: world_from_cam translation advances one
// unit per second along every valid translation direction (as if walking at a
// constant speed of 1) and stands still where no direction is known.
// Rotations are chained from the per-frame rotations; a failed frame holds
// the previous pose. Only the keyframe's and the current frame's features
// (and, for the tracking refinement, their images at VO resolution) are
// kept, so memory does not grow with the video (results are small structs).
// Each interval's speed proxy (RelativeMotion::parallax_rate_px_s) is
// final only after Finish(): the scale chain (speed_chain.h) fuses every
// interval's rate with the baseline ratios between neighbours at the end.
// The keyframe keeps its points' ranges (in the last rated interval's
// baseline) for this, a few KB, not a map.
//
//   VisualOdometry vo(options, camera, *extractor, *matcher);
//   while (auto frame = source->Next()) vo.AddFrame(frame->index, frame->t_s, gray);
//   std::vector<VoFrame> frames = vo.Finish();
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/features/features.h"
#include "core/geometry/camera.h"
#include "core/vo/vo_types.h"

namespace egonav::vo {

struct VoOptions {
  int process_width_px = 640;  // frames are shrunk to this width for VO (0 = native; never enlarged), <= 7680
  std::string ransac_method = "ransac";  // "ransac" | "magsac" (cv::USAC_MAGSAC)
  double ransac_threshold_px = 1.0;      // epipolar inlier threshold, pixels at VO resolution
  double ransac_confidence = 0.99999;    // RANSAC success probability
  // Polish E's (R, t) on its RANSAC inliers (EssentialOptions::refine):
  // per-interval direction error on 10 simulated hand-held walks, median
  // 10.5 -> 7.1 deg, p90 23.7 -> 21.3 deg.
  bool refine_essential = true;
  // Polish each match's position in the current frame to sub-pixel by
  // Lucas-Kanade tracking of the keyframe's patch around its keypoint
  // (match_refinement.h); a track that lands more than
  // track_refine_max_shift_px from the matched keypoint keeps the keypoint.
  // ORB's corners sit on whole pixels of their pyramid level. Measured on the
  // 14 simulated hand-held walks (ORB, default process, session 29): the
  // keyframe intervals' direction error median 7.3 -> 3.7 deg, p90 23.5 ->
  // 19.2 deg (SIFT without it: 1.1-1.7 deg median on three of them), labels
  // 90.9 -> 91.3 % (worst walk 85.4 -> 87.5 %); 0.5 ms per measured frame
  // (1000 keypoints, 640 px), default process 1080p60 3 % slower.
  bool track_refine = true;
  int track_refine_window_px = 11;          // tracked patch side, pixels at VO resolution (odd, 5..63)
  double track_refine_max_shift_px = 2.0;   // pixels at VO resolution
  double recover_pose_distance = 1e4;    // recoverPose distanceThresh, in baselines (large on purpose)
  double min_parallax_px = 6.0;          // derotated median parallax that makes a keyframe, pixels
  double max_keyframe_gap_s = 0.5;       // longest keyframe interval before declaring no translation
  // Derotated parallax (pixels at VO resolution) that a camera which does not
  // translate stays below (feature noise). An interval that ends its gap with
  // parallax between this and min_parallax_px is a slow translation: E is
  // tried on it, and if E gives no direction the interval is low_parallax
  // (translation unknown), never pure rotation / stationary.
  double static_parallax_px = 2.0;
  // A step straight back (or ahead) along the line of sight barely moves the
  // points in the middle of the view, often a far wall: over a whole gap, a
  // simulated 14 cm backward step showed a median of 1.6 px while the view's
  // edges moved 6 px. So an interval whose parallax at the 90th percentile
  // reaches this is tried with E as well, when it turned less than
  // `static_parallax_tail_max_rotation_deg`: a phone swinging round a person
  // turning on the spot moves along an arc, which is not a step (without the
  // bound, such a turn became a backward step). If E gives no direction the
  // median decides as before (pure rotation or stationary). Pixels at VO
  // resolution; 0 = off. Chosen on 4 simulated walks, over the gaps whose
  // median stayed below static_parallax_px and which turned less than 12 deg:
  // 14 of 16 standing still stayed below 5 px at the 90th percentile (the
  // other two, 5.0 and 6.8 px, go to E, and the speed gate keeps what E
  // finds in them slow); the 4 backward steps reached 5.0-9.2 px. Labels over
  // 14 hand-held walks 90.6 -> 90.9 % (seed 14's backward step, which VO had
  // called standing still: 84.8 -> 89.2 %).
  double static_parallax_tail_px = 5.0;
  double static_parallax_tail_max_rotation_deg = 12.0;  // degrees over the interval
  double pure_rotation_min_deg = 1.5;    // rotation over such an interval that means "turned on the spot"
  // The speed proxy (RelativeMotion::parallax_rate_px_s) divides each E
  // inlier's parallax by the sine of its angle to the travel direction; points
  // closer than this to +-t are left out (their sine is mostly noise), degrees.
  // Measured on the simulated walks: 17 deg beats 3 and 29 (bench/tune_preset).
  double speed_proxy_min_angle_deg = 17.0;
  // Scale chain (core/vo/speed_chain.h): each interval's parallax rate is
  // fused with the ratio of its baseline to the one before, measured on the
  // keyframe's points whose ranges the interval before triangulated (a fit
  // of the scaled motion to them, FitScaledMotion). Those ranges carry over
  // intervals without a direction (stops, turns on the spot), so the chain
  // bridges them. Measured on the simulated walks (bench/tune_preset): labels
  // 89.1 -> 90.6 % over the 10 tuning walks.
  bool speed_chain = true;
  // Points closer than this to +-t get no range for the chain (their
  // triangulation is noise), degrees. Walking towards the view, 17 deg
  // (speed_proxy_min_angle_deg) leaves too few points shared between intervals.
  double speed_chain_structure_min_angle_deg = 5.0;
  int speed_chain_min_points = 15;         // points with a range that the scaled-motion fit needs
  double speed_chain_threshold_px = 1.5;   // Cauchy scale of the scaled-motion fit, pixels at VO resolution
  double speed_chain_rate_sigma = 0.3;     // 1-sigma of a parallax rate, natural log units
  double speed_chain_slow_rate_sigma = 0.5;  // ... of an interval that reached max_keyframe_gap_s (low parallax)
  // A link's 1-sigma (log units): the fit's own sigma of log |T| times
  // `speed_chain_link_sigma_gain` (the fit ignores the ranges' own error),
  // and at least `speed_chain_min_link_sigma`.
  double speed_chain_link_sigma_gain = 3.0;
  double speed_chain_min_link_sigma = 0.05;
  // Floor speed (core/vo/floor_plane.h): each rated interval whose points
  // below the view's middle hold a floor plane (at least
  // speed_floor_min_points on it) also gets its baseline in camera heights,
  // fused with the chain as a speed of 1-sigma speed_floor_sigma (log
  // units) up to one unit factor for the whole video. It sets each chain's
  // level (a chain that begins after a turn on the spot, facing a far wall,
  // had started slow: walking was called late). Measured on the 14
  // simulated hand-held walks (session 29): the speed proxy against the true
  // speed, spread of the log per interval 0.205 -> 0.171 (median absolute
  // deviation per frame 0.171 -> 0.141), labels 91.3 -> 91.8 % (sigma 0.15 /
  // 0.25 / 0.6: 91.2 / 91.6 / 91.6 %). On the pipeline test's 6 s walk the
  // spread grows, 0.074 -> 0.090: few intervals, so the floor's own noise
  // shows.
  bool speed_floor = true;
  double speed_floor_sigma = 0.4;
  int speed_floor_min_points = 20;
  int min_matches = 25;                  // fewer matches to the keyframe: frame failed
  int min_inliers = 15;                  // fewer inliers: model rejected
  double rotation_threshold_px = 2.0;    // inlier threshold of the rotation-only fit, pixels
  // Forward/backward sign of t: fraction of triangulated E inliers that must
  // prefer t over -t; below it the interval gets no translation direction.
  double min_sign_support = 0.7;
  // Below this support, a direction pointing against the previous interval's
  // (more than 90 degrees apart, intervals less than 2 * max_keyframe_gap_s
  // apart) is flipped to agree with it: people rarely reverse in a blink.
  double sign_prior_support = 0.9;
  // Measure every Nth frame only (1 = all). Extraction and matching are what
  // cost; at 60 fps consecutive frames differ by far less than the VO
  // resolves, so ORB/SIFT run at 30 Hz (stride 2: labels as good as stride 1
  // on the simulated walks, twice the speed) and SuperPoint+LightGlue at e.g.
  // 15 Hz (stride 4). Skipped frames are marked `measured = false`; their
  // rotation is interpolated (slerp) between the measured frames around them,
  // the last frame of the video is always measured, and a skipped frame next
  // to a failure fails too. 0 = auto: callers that know the frame rate use
  // AutoFrameStride (pipeline::ProcessVideo does); VisualOdometry itself
  // treats 0 as 1.
  int frame_stride = 0;

  void Check() const;  // throws Error naming the field
};

// The stride that measures at about 30 Hz: 2 at 60 fps, 1 at 30 fps or less.
int AutoFrameStride(double fps);
// `options` with frame_stride 0 replaced by AutoFrameStride(fps). Throws
// Error when the stride leaves more than 0.25 s between measurements (a turn
// or a stop between two would be invented, not measured).
VoOptions WithResolvedFrameStride(VoOptions options, double fps);

nlohmann::json ToJson(const VoOptions& options);
VoOptions VoOptionsFromJson(const nlohmann::json& j, const std::string& where);

struct MeasuredPair;  // core/vo/feature_log.h
using MeasurementObserver = std::function<void(const MeasuredPair&)>;

class VisualOdometry {
 public:
  // `camera` is at the resolution of the frames passed to AddFrame.
  VisualOdometry(const VoOptions& options, const geometry::CameraIntrinsics& camera,
                 features::FeatureExtractor& extractor, features::FeatureMatcher& matcher);
  ~VisualOdometry();

  // Called for every measured frame with its keypoints, its matches to the
  // keyframe and the inliers of the model VO fitted last (the feature log).
  void SetMeasurementObserver(MeasurementObserver observer);
  // `gray` is 8-bit single channel at the camera's resolution.
  void AddFrame(int64_t index, double t_s, const cv::Mat& gray);
  // Frames whose results are final so far (the open keyframe interval is
  // pending), but for their speed proxy, which Finish() fuses.
  size_t FinalizedCount() const;

  // Seconds spent so far in each stage, for benchmarks.
  struct Timings {
    double extract_s = 0, match_s = 0, geometry_s = 0;
    int64_t frames = 0;
  };
  const Timings& GetTimings() const;
  // Closes the open interval and returns one result per frame, in order.
  std::vector<VoFrame> Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Everything needed to draw why VO decided what it did for one frame pair
// (GUI overlays, `egonav match`): keypoints, matches and the inlier mask.
struct PairInspection {
  features::Features features0, features1;
  std::vector<features::Match> matches;
  std::vector<uint8_t> inlier;  // per match: 1 = inlier of the essential matrix
  Eigen::Matrix3d R1_from_0 = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t1_from_0 = Eigen::Vector3d::Zero();  // unit
  double parallax_px = 0;
  FrameStatus status = FrameStatus::kFailed;
};
PairInspection InspectPair(const VoOptions& options, const geometry::CameraIntrinsics& camera,
                           features::FeatureExtractor& extractor, features::FeatureMatcher& matcher,
                           const cv::Mat& gray0, const cv::Mat& gray1);
// The same from features already extracted (a viewer stepping through one
// keyframe interval extracts the keyframe once). With the two images the
// matches are tracked to sub-pixel as VO does (VoOptions::track_refine),
// from the keyframe's points as detected: VO had tracked those on from the
// keyframe before, so its inliers can differ at the edges. Without the
// images the geometry uses the keypoints as detected.
PairInspection InspectFeatures(const VoOptions& options, const geometry::CameraIntrinsics& camera,
                               features::FeatureMatcher& matcher, features::Features features0,
                               features::Features features1, const cv::Mat& gray0 = {}, const cv::Mat& gray1 = {});

}  // namespace egonav::vo
