// Slow (about 20 s): SIFT on all 29 TUM pairs against the reference AUC.
#include <gtest/gtest.h>

#include "core/features/features.h"
#include "core/vo/relpose_eval.h"
#include "tests/test_support.h"

namespace egonav::vo {
namespace {

RelPoseReport Evaluate(const std::filesystem::path& dir, const std::string& type, int max_keypoints,
                       const RelPoseOptions& options, bool mutual) {
  features::ExtractorOptions eo;
  eo.type = type;
  eo.max_keypoints = max_keypoints;
  features::MatcherOptions mo;
  mo.ratio = 0.8f;
  mo.mutual = mutual;
  auto extractor = features::CreateClassicalExtractor(eo);
  auto matcher = features::CreateClassicalMatcher(mo);
  auto pairs = ReadRelPosePairs(dir / "pairs_with_gt.txt");
  EXPECT_EQ(pairs.size(), 29u);
  return EvaluateRelativePose(pairs, dir, *extractor, *matcher, options);
}

// Reference (README): OpenCV 4.6, SIFT (all keypoints), ratio 0.8 without a
// mutual check, RANSAC 1 px, prob 0.99999: AUC@5/10/20 = 68.0 / 82.6 / 91.3.
// Allow 2 points for RNG differences (with seed 0 the figures are exact).
TEST(RelPose, SiftReachesTheReferenceAuc) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "tum_fr3_office");
  RelPoseOptions reference;
  reference.method = "ransac";
  reference.threshold_px = 1.0;
  reference.refine = false;  // OpenCV's pipeline: the best sample's E
  RelPoseReport r = Evaluate(dir, "sift", -1, reference, false);
  EXPECT_GE(r.auc5, 66.0);
  EXPECT_GE(r.auc10, 80.6);
  EXPECT_GE(r.auc20, 89.3);
  EXPECT_EQ(r.failures, 0);
  EXPECT_EQ(r.rows.size(), 29u);
  EXPECT_LT(r.median_rot_err_deg, 1.5);
  nlohmann::json j = ToJson(r);
  EXPECT_DOUBLE_EQ(j.at("auc5").get<double>(), r.auc5);
  EXPECT_EQ(j.at("pairs").size(), 29u);
  EXPECT_EQ(r.sign_flips, 0);
}

// egonav's default configuration (mutual NN + ratio 0.8, RANSAC 1 px, the pose
// polished on its inliers) must at least match the reference; measured
// 75.7 / 88.0 / 94.0 (62.7 / 78.7 / 89.3 without the polish).
TEST(RelPose, DefaultConfigurationMatchesOrBeatsTheReference) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "tum_fr3_office");
  RelPoseReport r = Evaluate(dir, "sift", -1, RelPoseOptions{}, true);
  EXPECT_GE(r.auc5, 68.0);
  EXPECT_GE(r.auc10, 82.6);
  EXPECT_GE(r.auc20, 91.3);
  EXPECT_EQ(r.failures, 0);
  EXPECT_EQ(r.sign_flips, 0);
}

}  // namespace
}  // namespace egonav::vo
