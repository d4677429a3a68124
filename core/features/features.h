// Keypoints, descriptors and matches, and the interfaces every extractor and
// matcher implements (classical ones here, SuperPoint/LightGlue in learned/).
// VO code only sees these interfaces.
//
//   auto extractor = egonav::features::CreateClassicalExtractor(options);
//   auto matcher   = egonav::features::CreateClassicalMatcher(match_options);
//   Features a = extractor->Extract(gray0), b = extractor->Extract(gray1);
//   std::vector<Match> m = matcher->MatchFeatures(a, b);
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace egonav::features {

enum class DescriptorType {
  kFloat,   // CV_32F rows, compared with L2 (SIFT, SuperPoint)
  kBinary,  // CV_8U rows, compared with Hamming (ORB)
};

struct Features {
  std::vector<cv::Point2f> keypoints_px;  // pixel coordinates, (0,0) = centre of top-left pixel
  std::vector<float> scores;              // detector response, one per keypoint
  cv::Mat descriptors;                    // one row per keypoint
  DescriptorType type = DescriptorType::kFloat;
  cv::Size image_size;                    // size of the image the keypoints live in

  size_t size() const { return keypoints_px.size(); }
};

struct Match {
  int index0 = -1;    // into the first Features
  int index1 = -1;    // into the second Features
  float score = 0.f;  // confidence in [0, 1], higher is better
};

class FeatureExtractor {
 public:
  virtual ~FeatureExtractor() = default;
  virtual std::string Name() const = 0;
  // `gray` is 8-bit single channel. Never throws for blank images: returns no keypoints.
  virtual Features Extract(const cv::Mat& gray) = 0;
};

class FeatureMatcher {
 public:
  virtual ~FeatureMatcher() = default;
  virtual std::string Name() const = 0;
  // Empty when either side has no keypoints.
  virtual std::vector<Match> MatchFeatures(const Features& features0, const Features& features1) = 0;
};

// Options of the classical extractors.
struct ExtractorOptions {
  std::string type = "orb";  // "orb" | "sift" (learned: "superpoint", see learned/)
  int max_keypoints = 2000;  // upper bound on keypoints per image
  // ORB
  float orb_scale_factor = 1.2f;  // pyramid decimation ratio
  int orb_levels = 8;             // pyramid levels
  int orb_fast_threshold = 12;    // FAST threshold, grey levels
  bool orb_spread = true;         // keep the strongest corners per grid cell so they cover the image
  // SIFT
  double sift_contrast_threshold = 0.04;  // DoG contrast threshold (OpenCV default)
  double sift_edge_threshold = 10;        // edge rejection ratio

  void Check() const;  // throws Error naming the field
};

// Options of the classical matcher: mutual nearest neighbour with Lowe's ratio test.
struct MatcherOptions {
  std::string type = "mnn";  // "mnn" (learned: "lightglue")
  float ratio = 0.8f;        // accept when d1 < ratio * d2; 1 disables the test
  bool mutual = true;        // keep only mutual nearest neighbours
  void Check() const;
};

nlohmann::json ToJson(const ExtractorOptions& o);
nlohmann::json ToJson(const MatcherOptions& o);
ExtractorOptions ExtractorOptionsFromJson(const nlohmann::json& j, const std::string& where);
MatcherOptions MatcherOptionsFromJson(const nlohmann::json& j, const std::string& where);

std::unique_ptr<FeatureExtractor> CreateClassicalExtractor(const ExtractorOptions& options);
std::unique_ptr<FeatureMatcher> CreateClassicalMatcher(const MatcherOptions& options);

}  // namespace egonav::features
