#include <opencv2/imgproc.hpp>

#include "core/features/classical.h"
#include "core/features/keypoint_grid.h"

namespace egonav::features {
namespace {
// Corners detected per kept keypoint when spreading: enough for weak cells to
// contribute, few enough that detection stays cheap.
constexpr int kSpreadOversampling = 2;
constexpr int kAllKeypoints = 100000;
}  // namespace

Features ToFeatures(const std::vector<cv::KeyPoint>& keypoints, cv::Mat descriptors, DescriptorType type,
                    cv::Size image_size) {
  Features f;
  f.type = type;
  f.image_size = image_size;
  f.keypoints_px.reserve(keypoints.size());
  f.scores.reserve(keypoints.size());
  for (const cv::KeyPoint& kp : keypoints) {
    f.keypoints_px.push_back(kp.pt);
    f.scores.push_back(kp.response);
  }
  f.descriptors = descriptors.empty() ? cv::Mat(0, type == DescriptorType::kBinary ? 32 : 128,
                                                type == DescriptorType::kBinary ? CV_8U : CV_32F)
                                      : descriptors;
  return f;
}

OrbExtractor::OrbExtractor(const ExtractorOptions& options) : options_(options) {
  options_.Check();
  int n = options_.max_keypoints < 0 ? kAllKeypoints : options_.max_keypoints;
  if (options_.orb_spread) n *= kSpreadOversampling;
  orb_ = cv::ORB::create(n, options_.orb_scale_factor, options_.orb_levels, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                         options_.orb_fast_threshold);
}

Features OrbExtractor::Extract(const cv::Mat& image) {
  cv::Mat gray = image;
  if (!image.empty() && image.channels() != 1) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  if (gray.empty()) return ToFeatures({}, {}, DescriptorType::kBinary, image.size());
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  if (options_.orb_spread && options_.max_keypoints > 0) {
    orb_->detect(gray, keypoints);
    keypoints = SpreadOverGrid(std::move(keypoints), gray.size(), options_.max_keypoints);
    if (!keypoints.empty()) orb_->compute(gray, keypoints, descriptors);
  } else {
    orb_->detectAndCompute(gray, cv::noArray(), keypoints, descriptors);
  }
  return ToFeatures(keypoints, descriptors, DescriptorType::kBinary, gray.size());
}

}  // namespace egonav::features
