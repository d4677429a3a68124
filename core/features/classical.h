// The classical extractors and matcher behind CreateClassicalExtractor and
// CreateClassicalMatcher (features.h). Usable directly in tests and benches.
#pragma once

#include <opencv2/features2d.hpp>

#include "core/features/features.h"

namespace egonav::features {

// ORB (binary, Hamming). With `orb_spread`, detects more corners than needed
// and keeps the strongest per grid cell so that keypoints cover the image.
class OrbExtractor : public FeatureExtractor {
 public:
  explicit OrbExtractor(const ExtractorOptions& options);
  std::string Name() const override { return "orb"; }
  Features Extract(const cv::Mat& gray) override;

 private:
  ExtractorOptions options_;
  cv::Ptr<cv::ORB> orb_;
};

// SIFT (float, L2), OpenCV's implementation with nfeatures = max_keypoints.
class SiftExtractor : public FeatureExtractor {
 public:
  explicit SiftExtractor(const ExtractorOptions& options);
  std::string Name() const override { return "sift"; }
  Features Extract(const cv::Mat& gray) override;

 private:
  cv::Ptr<cv::SIFT> sift_;
};

// Mutual nearest neighbour with Lowe's ratio test, brute force over the full
// distance matrix (L2 for float descriptors, Hamming for binary ones).
// score = 1 - d1/d2 (the ratio margin; 1 when there is no second neighbour).
class MnnMatcher : public FeatureMatcher {
 public:
  explicit MnnMatcher(const MatcherOptions& options);
  std::string Name() const override { return "mnn"; }
  std::vector<Match> MatchFeatures(const Features& features0, const Features& features1) override;

 private:
  MatcherOptions options_;
};

// Fills `features` from OpenCV keypoints and descriptors.
Features ToFeatures(const std::vector<cv::KeyPoint>& keypoints, cv::Mat descriptors, DescriptorType type,
                    cv::Size image_size);

}  // namespace egonav::features
