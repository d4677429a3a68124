// Sub-pixel matches by tracking. A descriptor match pairs two detections,
// and a detection is only as precise as its detector: ORB's FAST corners lie
// on whole pixels of their pyramid level (1.2^L px at level L), so a match
// is off by up to a pixel or more, which is what a keyframe interval's few
// pixels of parallax are measured against. Lucas-Kanade tracking of the
// keyframe's patch into the current frame, started at the matched keypoint,
// moves that keypoint to where the patch actually went: the correspondence
// then holds to a fraction of a pixel even though the keyframe's point
// itself is where the detector put it.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/features/features.h"

namespace egonav::vo {

struct TrackingRefinement {
  int window_px = 11;           // side of the tracked patch, pixels at VO resolution (odd, >= 5)
  double max_shift_px = 2.0;    // a track that lands farther than this from its start is dropped (keeps the start)
};

// Moves each points1[i] to where pyramidal Lucas-Kanade tracking (one
// pyramid level above the image) of gray0's patch around points0[i] lands
// in gray1, starting from points1[i], when the track converges within
// `max_shift_px` of the start; the others stay. Returns how many moved.
// `gray0` and `gray1`: 8-bit single-channel images of the same size.
int RefineByTracking(const cv::Mat& gray0, const cv::Mat& gray1, const std::vector<cv::Point2f>& points0,
                     std::vector<cv::Point2f>& points1, const TrackingRefinement& options);

// `features1` with each matched keypoint moved by RefineByTracking from its
// match in `features0` (gray0's); the unmatched ones as detected.
features::Features WithTrackedMatches(const cv::Mat& gray0, const cv::Mat& gray1, const features::Features& features0,
                                      const features::Features& features1,
                                      const std::vector<features::Match>& matches, const TrackingRefinement& options);

}  // namespace egonav::vo
