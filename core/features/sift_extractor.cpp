#include <opencv2/imgproc.hpp>

#include "core/features/classical.h"

namespace egonav::features {

SiftExtractor::SiftExtractor(const ExtractorOptions& options) {
  options.Check();
  // nfeatures = 0 keeps every keypoint in OpenCV.
  sift_ = cv::SIFT::create(options.max_keypoints < 0 ? 0 : options.max_keypoints, 3, options.sift_contrast_threshold,
                           options.sift_edge_threshold, 1.6);
}

Features SiftExtractor::Extract(const cv::Mat& image) {
  cv::Mat gray = image;
  if (!image.empty() && image.channels() != 1) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  if (gray.empty()) return ToFeatures({}, {}, DescriptorType::kFloat, image.size());
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  sift_->detectAndCompute(gray, cv::noArray(), keypoints, descriptors);
  return ToFeatures(keypoints, descriptors, DescriptorType::kFloat, gray.size());
}

}  // namespace egonav::features
