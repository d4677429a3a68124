#include <set>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/features/classical.h"
#include "core/features/features.h"
#include "core/features/keypoint_grid.h"
#include "core/util/error.h"
#include "tests/test_support.h"

namespace egonav::features {
namespace {

const char* kImage = "images/1341847980.722988.png";

cv::Mat KnownHomography() {
  // 8 degrees in-plane rotation, 0.9 scale, a little perspective.
  double a = 8 * CV_PI / 180, s = 0.9;
  cv::Mat H = (cv::Mat_<double>(3, 3) << s * std::cos(a), -s * std::sin(a), 60, s * std::sin(a), s * std::cos(a), -10,
               2e-5, 1e-5, 1);
  return H;
}

double ConsistentFraction(const Features& f0, const Features& f1, const std::vector<Match>& matches,
                          const cv::Mat& H) {
  std::vector<cv::Point2f> p0, p1, warped;
  for (const Match& m : matches) {
    p0.push_back(f0.keypoints_px[m.index0]);
    p1.push_back(f1.keypoints_px[m.index1]);
  }
  cv::perspectiveTransform(p0, warped, H);
  int good = 0;
  for (size_t i = 0; i < p0.size(); ++i) good += cv::norm(warped[i] - p1[i]) < 3.0;
  return matches.empty() ? 0 : static_cast<double>(good) / matches.size();
}

class Homography : public ::testing::TestWithParam<std::string> {};

TEST_P(Homography, MatchesAgreeWithAKnownWarp) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "tum_fr3_office");
  cv::Mat gray0 = cv::imread((dir / kImage).string(), cv::IMREAD_GRAYSCALE), gray1;
  ASSERT_FALSE(gray0.empty());
  cv::Mat H = KnownHomography();
  cv::warpPerspective(gray0, gray1, H, gray0.size());
  ExtractorOptions eo;
  eo.type = GetParam();
  eo.max_keypoints = 1500;
  auto extractor = CreateClassicalExtractor(eo);
  auto matcher = CreateClassicalMatcher({});
  Features f0 = extractor->Extract(gray0), f1 = extractor->Extract(gray1);
  EXPECT_GT(f0.size(), 500u);
  EXPECT_LE(f0.size(), 1500u);
  EXPECT_EQ(f0.descriptors.rows, static_cast<int>(f0.size()));
  EXPECT_EQ(f0.scores.size(), f0.size());
  EXPECT_EQ(f0.image_size, gray0.size());
  std::vector<Match> matches = matcher->MatchFeatures(f0, f1);
  EXPECT_GT(matches.size(), 200u);
  EXPECT_GT(ConsistentFraction(f0, f1, matches, H), 0.9);
  for (const Match& m : matches) {
    EXPECT_GE(m.score, 0.f);
    EXPECT_LE(m.score, 1.f);
  }
}

INSTANTIATE_TEST_SUITE_P(Extractors, Homography, ::testing::Values("orb", "sift"));

TEST(Extractors, BlankAndEmptyImagesGiveNoKeypoints) {
  for (const char* type : {"orb", "sift"}) {
    ExtractorOptions eo;
    eo.type = type;
    auto extractor = CreateClassicalExtractor(eo);
    Features blank = extractor->Extract(cv::Mat(240, 320, CV_8UC1, cv::Scalar(128)));
    EXPECT_EQ(blank.size(), 0u) << type;
    EXPECT_EQ(blank.image_size, cv::Size(320, 240));
    EXPECT_EQ(extractor->Extract(cv::Mat()).size(), 0u);
    auto matcher = CreateClassicalMatcher({});
    EXPECT_TRUE(matcher->MatchFeatures(blank, blank).empty());
  }
}

TEST(Extractors, OrbSpreadCoversMoreOfTheImage) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "tum_fr3_office");
  cv::Mat gray = cv::imread((dir / kImage).string(), cv::IMREAD_GRAYSCALE);
  auto occupied = [&](bool spread) {
    ExtractorOptions eo;
    eo.max_keypoints = 500;
    eo.orb_spread = spread;
    Features f = CreateClassicalExtractor(eo)->Extract(gray);
    std::set<int> cells;
    for (const auto& p : f.keypoints_px) cells.insert(static_cast<int>(p.y / 80) * 8 + static_cast<int>(p.x / 80));
    return cells.size();
  };
  EXPECT_GT(occupied(true), occupied(false));
}

TEST(Grid, KeepsTheStrongestPerCellThenFillsUp) {
  std::vector<cv::KeyPoint> kps;
  for (int i = 0; i < 10; ++i) kps.emplace_back(cv::Point2f(5.f + i, 5.f), 1.f, -1.f, 10.f + i);  // one crowded cell
  kps.emplace_back(cv::Point2f(95.f, 95.f), 1.f, -1.f, 1.f);  // a weak one elsewhere
  auto kept = SpreadOverGrid(kps, cv::Size(100, 100), 4, 2);
  ASSERT_EQ(kept.size(), 4u);
  bool weak_kept = false;
  for (const auto& k : kept) weak_kept |= k.response == 1.f;
  EXPECT_TRUE(weak_kept);
  EXPECT_EQ(kept.front().response, 19.f);
}

Features FloatFeatures(const std::vector<std::vector<float>>& rows) {
  Features f;
  f.type = DescriptorType::kFloat;
  f.descriptors = cv::Mat(static_cast<int>(rows.size()), 4, CV_32F);
  for (size_t r = 0; r < rows.size(); ++r) {
    for (int c = 0; c < 4; ++c) f.descriptors.at<float>(static_cast<int>(r), c) = rows[r][c];
    f.keypoints_px.emplace_back(static_cast<float>(r), 0.f);
    f.scores.push_back(1.f);
  }
  return f;
}

TEST(MnnMatcher, RatioTestRejectsAmbiguousMatches) {
  Features f0 = FloatFeatures({{0, 0, 0, 0}, {10, 10, 0, 0}});
  // Descriptor 0 has two near-equal candidates; descriptor 1 one clear one.
  Features f1 = FloatFeatures({{1, 0, 0, 0}, {0, 1.1f, 0, 0}, {10, 10, 0.5f, 0}});
  MatcherOptions mo;
  mo.ratio = 0.8f;
  auto m = MnnMatcher(mo).MatchFeatures(f0, f1);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].index0, 1);
  EXPECT_EQ(m[0].index1, 2);
  EXPECT_GT(m[0].score, 0.9f);
  mo.ratio = 1.f;
  EXPECT_EQ(MnnMatcher(mo).MatchFeatures(f0, f1).size(), 2u);
}

TEST(MnnMatcher, MutualCheckKeepsOnlyTheMutualNearest) {
  Features f0 = FloatFeatures({{0, 0, 0, 0}, {2, 0, 0, 0}});
  Features f1 = FloatFeatures({{0.5f, 0, 0, 0}});  // nearest of both, but its own nearest is f0[0]
  MatcherOptions mo;
  mo.ratio = 1.f;
  auto m = MnnMatcher(mo).MatchFeatures(f0, f1);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].index0, 0);
  mo.mutual = false;
  EXPECT_EQ(MnnMatcher(mo).MatchFeatures(f0, f1).size(), 2u);
}

TEST(MnnMatcher, HammingForBinaryDescriptors) {
  Features f0, f1;
  f0.type = f1.type = DescriptorType::kBinary;
  f0.descriptors = cv::Mat::zeros(2, 32, CV_8U);
  f0.descriptors.at<uint8_t>(1, 0) = 0xff;  // 8 bits apart from row 0
  f1.descriptors = f0.descriptors.clone();
  f1.descriptors.at<uint8_t>(0, 5) = 0x01;  // 1 bit from f0[0]
  f1.descriptors.at<uint8_t>(1, 5) = 0x01;  // 1 bit from f0[1]
  for (int i = 0; i < 2; ++i) {
    f0.keypoints_px.emplace_back(0.f, 0.f);
    f1.keypoints_px.emplace_back(0.f, 0.f);
  }
  auto m = CreateClassicalMatcher({})->MatchFeatures(f0, f1);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].index1, 0);
  EXPECT_EQ(m[1].index1, 1);
  EXPECT_NEAR(m[0].score, 1.f - 1.f / 9.f, 1e-6);  // d1 = 1, d2 = 9
}

TEST(MnnMatcher, MismatchedDescriptorsAreAnError) {
  Features f0 = FloatFeatures({{0, 0, 0, 0}});
  Features f1;
  f1.type = DescriptorType::kBinary;
  f1.descriptors = cv::Mat::zeros(1, 32, CV_8U);
  f1.keypoints_px.emplace_back(0.f, 0.f);
  EXPECT_THROW(CreateClassicalMatcher({})->MatchFeatures(f0, f1), Error);
}

TEST(Factory, RejectsUnknownTypesAndBadOptions) {
  ExtractorOptions eo;
  eo.type = "superpoint";
  EXPECT_THROW(CreateClassicalExtractor(eo), Error);
  MatcherOptions mo;
  mo.ratio = 1.5f;
  EXPECT_THROW(CreateClassicalMatcher(mo), Error);
  ExtractorOptions round = ExtractorOptionsFromJson(ToJson(ExtractorOptions{}), "test");
  EXPECT_EQ(round.orb_spread, true);
}

}  // namespace
}  // namespace egonav::features
