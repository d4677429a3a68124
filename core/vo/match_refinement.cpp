#include "core/vo/match_refinement.h"

#include <opencv2/video/tracking.hpp>

#include "core/util/error.h"

namespace egonav::vo {

int RefineByTracking(const cv::Mat& gray0, const cv::Mat& gray1, const std::vector<cv::Point2f>& points0,
                     std::vector<cv::Point2f>& points1, const TrackingRefinement& options) {
  if (points0.size() != points1.size())
    throw Error("match refinement", "", std::to_string(points0.size()) + " points in the first image but " +
                                            std::to_string(points1.size()) + " in the second");
  if (gray0.type() != CV_8UC1 || gray1.type() != CV_8UC1 || gray0.size() != gray1.size())
    throw Error("match refinement", "", "expected two 8-bit grey images of the same size");
  if (points0.empty()) return 0;
  // One level above the image: the start is already within a pixel or two,
  // so a coarser pyramid only adds chances to jump to a similar patch.
  constexpr int kPyramidLevels = 1;
  constexpr int kMaxIterations = 20;
  constexpr double kConvergedPx = 0.01;
  std::vector<cv::Point2f> tracked = points1;
  std::vector<uint8_t> found;
  std::vector<float> error;
  cv::calcOpticalFlowPyrLK(gray0, gray1, points0, tracked, found, error,
                           cv::Size(options.window_px, options.window_px), kPyramidLevels,
                           cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, kMaxIterations,
                                            kConvergedPx),
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  int moved = 0;
  for (size_t i = 0; i < points1.size(); ++i)
    if (found[i] && cv::norm(tracked[i] - points1[i]) <= options.max_shift_px) {
      points1[i] = tracked[i];
      ++moved;
    }
  return moved;
}

features::Features WithTrackedMatches(const cv::Mat& gray0, const cv::Mat& gray1, const features::Features& features0,
                                      const features::Features& features1,
                                      const std::vector<features::Match>& matches, const TrackingRefinement& options) {
  std::vector<cv::Point2f> points0, points1;
  points0.reserve(matches.size());
  points1.reserve(matches.size());
  for (const features::Match& m : matches) {
    points0.push_back(features0.keypoints_px.at(static_cast<size_t>(m.index0)));
    points1.push_back(features1.keypoints_px.at(static_cast<size_t>(m.index1)));
  }
  RefineByTracking(gray0, gray1, points0, points1, options);
  features::Features tracked = features1;  // the descriptors are shared, not copied
  for (size_t i = 0; i < matches.size(); ++i) tracked.keypoints_px[static_cast<size_t>(matches[i].index1)] = points1[i];
  return tracked;
}

}  // namespace egonav::vo
