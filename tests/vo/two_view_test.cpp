#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "core/vo/two_view.h"
#include "tests/vo/vo_test_support.h"

namespace egonav::vo {
namespace {

using testing::AngleDeg;
using testing::TumCamera;

// Synthetic correspondences: random points seen by two cameras.
Correspondences Synthetic(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, int n, double outlier_fraction,
                          double noise_px, uint32_t seed) {
  auto cam = TumCamera();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), depth(2, 8), px(0, 640);
  std::normal_distribution<double> noise(0, noise_px);
  features::Features f0, f1;
  std::vector<features::Match> matches;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d X(u(rng) * 3, u(rng) * 2, depth(rng));
    Eigen::Vector3d Y = R * X + t;
    cv::Point2f p0(static_cast<float>(cam.fx * X.x() / X.z() + cam.cx), static_cast<float>(cam.fy * X.y() / X.z() + cam.cy));
    cv::Point2f p1(static_cast<float>(cam.fx * Y.x() / Y.z() + cam.cx + noise(rng)),
                   static_cast<float>(cam.fy * Y.y() / Y.z() + cam.cy + noise(rng)));
    if (i < outlier_fraction * n) p1 = cv::Point2f(static_cast<float>(px(rng)), static_cast<float>(px(rng) * 0.75));
    f0.keypoints_px.push_back(p0);
    f1.keypoints_px.push_back(p1);
    matches.push_back({i, i, 1.f});
  }
  return MakeCorrespondences(cam, cam, f0, f1, matches);
}

TEST(TwoView, RotationFitRecoversPureRotationDespiteOutliers) {
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  Correspondences c = Synthetic(R, Eigen::Vector3d::Zero(), 300, 0.3, 0.3, 1);
  RotationFit fit = FitRotation(c, TumCamera(), 2.0, 0.999, 15, 7);
  ASSERT_TRUE(fit.valid);
  EXPECT_LT(AngleDeg(fit.R1_from_0, R), 0.02);
  EXPECT_NEAR(fit.inliers, 210, 5);
  EXPECT_LT(DerotatedParallaxPx(c, TumCamera(), fit.R1_from_0), 1.0);
  // Deterministic for a seed.
  EXPECT_EQ(FitRotation(c, TumCamera(), 2.0, 0.999, 15, 7).R1_from_0, fit.R1_from_0);
}

TEST(TwoView, EssentialRecoversForwardMotionWithTheRightSign) {
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Vector3d position(0.05, 0.0, 0.3);  // camera 1 in camera-0 coordinates: forward and a bit right
  Eigen::Vector3d t = -R * position;
  Correspondences c = Synthetic(R, t, 300, 0.2, 0.3, 2);
  RotationFit rot = FitRotation(c, TumCamera(), 2.0, 0.999, 15, 1);
  EXPECT_GT(DerotatedParallaxPx(c, TumCamera(), rot.R1_from_0), 6.0);
  EssentialFit e = FitEssential(c, 537.3, {});
  ASSERT_TRUE(e.valid);
  EXPECT_LT(AngleDeg(e.R1_from_0, R), 0.1);
  Eigen::Vector3d est = -(e.R1_from_0.transpose() * e.t1_from_0);
  EXPECT_LT(std::acos(est.normalized().dot(position.normalized())) * 180 / 3.14159, 2.0);
  EXPECT_GT(e.SignSupport(), 0.95);
  EXPECT_GT(e.inliers, 220);
}

// A small baseline (a keyframe interval of a slow walk: ~4 px of parallax)
// with 0.5 px of noise: the direction of OpenCV's best 5-point sample is
// polished on all inliers, which must bring it closer to the truth, and the
// polished E's inliers are re-selected by the same threshold.
TEST(TwoView, RefiningTheEssentialOnItsInliersImprovesALowParallaxDirection) {
  double raw_sum = 0, refined_sum = 0;
  int trials = 0;
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    Eigen::Matrix3d R = Eigen::AngleAxisd(0.02, Eigen::Vector3d(0.1, 1, 0).normalized()).toRotationMatrix();
    Eigen::Vector3d position(0.03, -0.005, 0.02);  // camera 1 in camera-0 coordinates
    Eigen::Vector3d t = -R * position;
    Correspondences c = Synthetic(R, t, 300, 0.15, 0.5, 100 + seed);
    EssentialOptions raw_options;
    raw_options.refine = false;
    EssentialFit raw = FitEssential(c, 537.3, raw_options);
    EssentialFit refined = FitEssential(c, 537.3, {});
    ASSERT_TRUE(raw.valid && refined.valid) << seed;
    const auto error_deg = [&](const EssentialFit& e) {
      Eigen::Vector3d est = -(e.R1_from_0.transpose() * e.t1_from_0);
      return std::acos(std::clamp(est.normalized().dot(position.normalized()), -1.0, 1.0)) * 180 / 3.14159265;
    };
    raw_sum += error_deg(raw);
    refined_sum += error_deg(refined);
    ++trials;
    EXPECT_GT(refined.SignSupport(), 0.9) << seed;
    // The outliers (the first 15 %) stay out, the inliers are re-selected.
    int outliers_in = 0;
    for (int i = 0; i < 45; ++i) outliers_in += refined.inlier[static_cast<size_t>(i)];
    EXPECT_LE(outliers_in, 2) << seed;
    EXPECT_GE(refined.inliers, 230) << seed;
    EXPECT_EQ(refined.inliers, std::count(refined.inlier.begin(), refined.inlier.end(), 1)) << seed;
  }
  const double raw_mean = raw_sum / trials, refined_mean = refined_sum / trials;
  EXPECT_LT(refined_mean, 0.5 * raw_mean) << "5-point " << raw_mean << " deg, refined " << refined_mean << " deg";
  EXPECT_LT(refined_mean, 6.0);  // 5.0 against 13.5 for the 5-point samples
}

// Points at one range from camera 0, spread over its view, seen after a
// translation `position` (camera 1 in camera-0 coordinates, no rotation).
Correspondences AtRange(double range_m, const Eigen::Vector3d& position, int n, uint32_t seed) {
  auto cam = TumCamera();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  features::Features f0, f1;
  std::vector<features::Match> matches;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d X = range_m * Eigen::Vector3d(u(rng) * 0.5, u(rng) * 0.4, 1).normalized();
    Eigen::Vector3d Y = X - position;
    f0.keypoints_px.emplace_back(cam.fx * X.x() / X.z() + cam.cx, cam.fy * X.y() / X.z() + cam.cy);
    f1.keypoints_px.emplace_back(cam.fx * Y.x() / Y.z() + cam.cx, cam.fy * Y.y() / Y.z() + cam.cy);
    matches.push_back({i, i, 1.f});
  }
  return MakeCorrespondences(cam, cam, f0, f1, matches);
}

TEST(TwoView, TransverseParallaxIsSpeedOverRangeWhereverTheCameraLooks) {
  const double focal = TumCamera().fx, range = 4.0, step = 0.1;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const double expected = focal * step / range;
  for (const Eigen::Vector3d& direction :
       {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 1).normalized()}) {
    Correspondences c = AtRange(range, step * direction, 400, 5);
    std::vector<uint8_t> all(c.size(), 1);
    EXPECT_NEAR(TransverseParallaxPx(c, focal, I, -direction, all, 0.3), expected, 0.02 * expected)
        << direction.transpose();
  }
  // The plain derotated parallax of walking straight at the view is a fraction of walking sideways.
  Correspondences ahead = AtRange(range, step * Eigen::Vector3d::UnitZ(), 400, 5);
  Correspondences aside = AtRange(range, step * Eigen::Vector3d::UnitX(), 400, 5);
  EXPECT_LT(DerotatedParallaxPx(ahead, TumCamera(), I), 0.5 * DerotatedParallaxPx(aside, TumCamera(), I));
  // Walking at the view moves the edges most: quantiles grow with the distance from the focus of expansion.
  const double median = DerotatedParallaxPx(ahead, TumCamera(), I);
  const double edges = DerotatedParallaxPx(ahead, TumCamera(), I, 0.9);
  EXPECT_GT(edges, 1.3 * median);
  EXPECT_LE(DerotatedParallaxPx(ahead, TumCamera(), I, 0.0), median);
  EXPECT_GE(DerotatedParallaxPx(ahead, TumCamera(), I, 1.0), edges);
  // Outliers and points near the focus of expansion are left out; none left: 0.
  std::vector<uint8_t> none(ahead.size(), 0);
  EXPECT_EQ(TransverseParallaxPx(ahead, focal, I, -Eigen::Vector3d::UnitZ(), none, 0.3), 0.0);
  EXPECT_EQ(TransverseParallaxPx(ahead, focal, I, -Eigen::Vector3d::UnitZ(), std::vector<uint8_t>(ahead.size(), 1), 1.5),
            0.0);
}

TEST(TwoView, InverseRangesAreBaselineOverRangeInEitherCamera) {
  const Eigen::Vector3d position(0.08, 0.0, 0.15);  // camera 1 in camera 0, no rotation
  const double range = 3.0;
  Correspondences c = AtRange(range, position, 200, 9);
  std::vector<uint8_t> all(c.size(), 1);
  all[0] = 0;  // an outlier gets no range
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const std::vector<double> u0 = InverseRanges(c, I, -position, all, 0.1, 0);
  const std::vector<double> u1 = InverseRanges(c, I, -position, all, 0.1, 1);
  EXPECT_TRUE(std::isnan(u0[0]) && std::isnan(u1[0]));
  int checked = 0;
  int checked0 = 0, checked1 = 0;
  for (size_t i = 1; i < c.size(); ++i) {
    const Eigen::Vector3d X = range * c.bearing0[i];
    if (!std::isnan(u0[i])) {  // NaN: too near the focus of expansion seen from camera 0
      ++checked0;
      EXPECT_NEAR(u0[i], position.norm() / range, 2e-3) << i;
    }
    if (!std::isnan(u1[i])) {
      ++checked1;
      EXPECT_NEAR(u1[i], position.norm() / (X - position).norm(), 2e-3) << i;
    }
  }
  EXPECT_GT(checked0, 150);
  EXPECT_GT(checked1, 150);
}

// Camera 0 sees points at ranges 2-8 m with known inverse ranges in units of
// `unit_m` (the baseline of an interval before); camera 1 is at `position`
// (camera-0 coordinates), rotated by R1_from_0.
struct ScaledScene {
  Correspondences c;
  std::vector<double> inverse_range0;
};
ScaledScene MakeScaledScene(const Eigen::Matrix3d& R1_from_0, const Eigen::Vector3d& position, double unit_m,
                            double noise_px, double outlier_fraction, uint32_t seed) {
  const auto cam = TumCamera();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), depth(2, 8), px(0, 640);
  std::normal_distribution<double> noise(0, 1);
  features::Features f0, f1;
  std::vector<features::Match> matches;
  ScaledScene s;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d X(u(rng) * 3, u(rng) * 2, depth(rng));
    const Eigen::Vector3d Y = R1_from_0 * (X - position);
    f0.keypoints_px.emplace_back(cam.fx * X.x() / X.z() + cam.cx, cam.fy * X.y() / X.z() + cam.cy);
    cv::Point2f p1(static_cast<float>(cam.fx * Y.x() / Y.z() + cam.cx + noise_px * noise(rng)),
                   static_cast<float>(cam.fy * Y.y() / Y.z() + cam.cy + noise_px * noise(rng)));
    if (i < outlier_fraction * 300) p1 = cv::Point2f(static_cast<float>(px(rng)), static_cast<float>(px(rng) * 0.75));
    f1.keypoints_px.push_back(p1);
    matches.push_back({i, i, 1.f});
    s.inverse_range0.push_back(unit_m / X.norm());
  }
  s.c = MakeCorrespondences(cam, cam, f0, f1, matches);
  return s;
}

TEST(TwoView, ScaledMotionGivesTheBaselineInTheRangesUnit) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.04, Eigen::Vector3d(0.1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::Vector3d position(0.03, -0.01, 0.12);
  const double unit_m = 0.2;  // the interval before moved 0.2 m
  ScaledScene exact = MakeScaledScene(R, position, unit_m, 0.0, 0.0, 4);
  ScaledMotionFit fit = FitScaledMotion(exact.c, exact.inverse_range0, Eigen::Matrix3d::Identity(), 537.3, 1.5, 15);
  ASSERT_TRUE(fit.valid);
  EXPECT_EQ(fit.points, 300);
  EXPECT_LT(AngleDeg(fit.R1_from_0, R), 1e-3);
  EXPECT_NEAR(fit.T1_from_0.norm(), position.norm() / unit_m, 1e-3);
  EXPECT_LT(std::acos((-fit.R1_from_0.transpose() * fit.T1_from_0).normalized().dot(position.normalized())), 1e-3);
  // With noise and outliers: the ratio within 3 %, its sigma honest, outliers flagged.
  ScaledScene noisy = MakeScaledScene(R, position, unit_m, 0.5, 0.2, 4);
  fit = FitScaledMotion(noisy.c, noisy.inverse_range0, Eigen::Matrix3d::Identity(), 537.3, 1.5, 15);
  ASSERT_TRUE(fit.valid);
  EXPECT_NEAR(fit.T1_from_0.norm() / (position.norm() / unit_m), 1.0, 0.03);
  EXPECT_GT(fit.log_norm_sigma, 0.0);
  EXPECT_LT(fit.log_norm_sigma, 0.03);
  int flagged_outliers = 0, kept = 0;
  for (int i = 0; i < 300; ++i) (i < 60 ? flagged_outliers : kept) += i < 60 ? !fit.inlier[i] : fit.inlier[i];
  EXPECT_GE(flagged_outliers, 55);
  EXPECT_GE(kept, 230);
}

TEST(TwoView, ScaledMotionOfAPureRotationHasNoBaseline) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.06, Eigen::Vector3d::UnitY()).toRotationMatrix();
  ScaledScene s = MakeScaledScene(R, Eigen::Vector3d::Zero(), 0.2, 0.3, 0.0, 5);
  ScaledMotionFit fit = FitScaledMotion(s.c, s.inverse_range0, Eigen::Matrix3d::Identity(), 537.3, 1.5, 15);
  ASSERT_TRUE(fit.valid);
  EXPECT_LT(fit.T1_from_0.norm(), 0.02);  // < 4 mm against the 0.2 m unit
  EXPECT_LT(AngleDeg(fit.R1_from_0, R), 0.05);
  // Too few points with a range: no fit.
  std::vector<double> few(s.c.size(), std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < 10; ++i) few[i] = s.inverse_range0[i];
  EXPECT_FALSE(FitScaledMotion(s.c, few, Eigen::Matrix3d::Identity(), 537.3, 1.5, 15).valid);
  // Points at infinity (u = 0) say nothing about T: they do not count.
  std::vector<double> at_infinity(s.c.size(), 0.0);
  for (int i = 0; i < 10; ++i) at_infinity[i] = s.inverse_range0[i];
  const ScaledMotionFit infinite = FitScaledMotion(s.c, at_infinity, Eigen::Matrix3d::Identity(), 537.3, 1.5, 15);
  EXPECT_EQ(infinite.points, 10);
  EXPECT_FALSE(infinite.valid);
}

TEST(TwoView, ScaledMotionFromAFarOffStartIsRightOrInvalid) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.04, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d position(0.02, 0.0, 0.15);
  ScaledScene s = MakeScaledScene(R, position, 0.2, 0.3, 0.0, 6);
  for (double off_deg : {5.0, 30.0, 60.0, 90.0}) {
    const Eigen::Matrix3d start = Eigen::AngleAxisd(off_deg * 3.14159265 / 180, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix() * R;
    const ScaledMotionFit fit = FitScaledMotion(s.c, s.inverse_range0, start, 537.3, 1.5, 15);
    if (!fit.valid) continue;  // not converged: no link, which is safe
    EXPECT_NEAR(fit.T1_from_0.norm() / (position.norm() / 0.2), 1.0, 0.03) << off_deg << " deg off";
    EXPECT_LT(AngleDeg(fit.R1_from_0, R), 0.1) << off_deg << " deg off";
  }
  EXPECT_TRUE(FitScaledMotion(s.c, s.inverse_range0, R, 537.3, 1.5, 15).valid);
}

TEST(TwoView, TooFewCorrespondencesAreNotAFit) {
  Correspondences c = Synthetic(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 3, 0, 0, 3);
  EXPECT_FALSE(FitEssential(c, 537.3, {}).valid);
  EXPECT_FALSE(FitRotation(c, TumCamera(), 2.0, 0.999, 15, 1).valid);
  EXPECT_FALSE(FitRotation(Correspondences{}, TumCamera(), 2.0, 0.999, 15, 1).valid);
  EXPECT_EQ(DerotatedParallaxPx(Correspondences{}, TumCamera(), Eigen::Matrix3d::Identity()), 0.0);
}

}  // namespace
}  // namespace egonav::vo
