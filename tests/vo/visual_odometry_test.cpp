#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "core/features/features.h"
#include "core/geometry/rotation.h"
#include "core/util/error.h"
#include "core/vo/relpose_eval.h"
#include "core/vo/visual_odometry.h"
#include "tests/test_support.h"
#include "tests/vo/vo_test_support.h"

namespace egonav::vo {
namespace {

using testing::AngleDeg;
using testing::Pipeline;
using testing::Rotated;
using testing::TumCamera;


cv::Mat LoadTum(const std::filesystem::path& dir, const std::string& name) {
  cv::Mat gray = cv::imread((dir / name).string(), cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(gray.empty()) << name;
  return gray;
}

TEST(VisualOdometry, PureRotationIsMeasuredWithoutInventingTranslation) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "tum_fr3_office");
  cv::Mat base = LoadTum(dir, testing::kTumImage);
  Pipeline p;
  VisualOdometry vo({}, TumCamera(), *p.extractor, *p.matcher);
  const int n = 33;
  const double fps = 30;
  std::vector<Eigen::Matrix3d> R_i_from_0;  // camera i's coordinates from camera 0's
  for (int i = 0; i < n; ++i) {
    // Yaw 0.6 deg per frame plus a slow pitch: a head turning.
    double yaw = 0.6 * i * 3.14159265 / 180, pitch = 0.1 * i * 3.14159265 / 180;
    Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX())).toRotationMatrix();
    R_i_from_0.push_back(R);
    vo.AddFrame(i, i / fps, Rotated(base, TumCamera(), R));
  }
  EXPECT_EQ(vo.FinalizedCount(), 31u);  // keyframe intervals closed at t = 0.5 s and 1.0 s
  auto frames = vo.Finish();
  ASSERT_EQ(frames.size(), static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const VoFrame& f = frames[i];
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(f.diagnostics.status, i <= 30 ? FrameStatus::kPureRotation : FrameStatus::kLowParallax);
    EXPECT_TRUE(f.motion.rotation_valid);
    EXPECT_FALSE(f.motion.translation_valid);
    EXPECT_EQ(f.motion.stationary, i <= 30);  // pure rotation: translation known to be zero
    EXPECT_EQ(f.motion.direction_in_prev, Eigen::Vector3d::Zero());
    EXPECT_LT(f.diagnostics.parallax_px, 1.0);
    if (i == 0) continue;
    // prev_R_curr: the current camera's orientation in the previous camera's frame.
    Eigen::Matrix3d truth = R_i_from_0[i - 1] * R_i_from_0[i].transpose();
    EXPECT_LT(AngleDeg(f.motion.prev_R_curr, truth), 0.05);
    EXPECT_NEAR(f.motion.dt_s, 1 / fps, 1e-9);
    EXPECT_LT(AngleDeg(f.world_from_cam.rotation(), R_i_from_0[i].transpose()), 0.15);
    EXPECT_LT(f.world_from_cam.translation().norm(), 1e-12);
  }
}

TEST(VisualOdometry, StandingStillIsStationary) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "tum_fr3_office");
  cv::Mat base = LoadTum(dir, testing::kTumImage);
  Pipeline p;
  VisualOdometry vo({}, TumCamera(), *p.extractor, *p.matcher);
  cv::RNG rng(3);
  for (int i = 0; i < 31; ++i) {
    cv::Mat noise(base.size(), CV_16S), noisy;
    rng.fill(noise, cv::RNG::NORMAL, 0, 3);
    cv::Mat base16;
    base.convertTo(base16, CV_16S);
    cv::Mat sum = base16 + noise;
    sum.convertTo(noisy, CV_8U);
    vo.AddFrame(i, i / 30.0, noisy);
  }
  auto frames = vo.Finish();
  ASSERT_EQ(frames.size(), 31u);
  for (const VoFrame& f : frames) {
    SCOPED_TRACE("frame " + std::to_string(f.index));
    EXPECT_EQ(f.diagnostics.status, FrameStatus::kStationary);
    if (f.index > 0) EXPECT_GT(f.diagnostics.inlier_ratio, 0.8);
    EXPECT_TRUE(f.motion.stationary);
    EXPECT_FALSE(f.motion.translation_valid);
    EXPECT_LT(geometry::RotationAngle(f.motion.prev_R_curr) * 180 / 3.14159265, 0.05);
    EXPECT_LT(f.diagnostics.parallax_px, 1.0);
  }
}

// Consecutive TUM frames about 1 s apart: parallax is large, every frame is a
// keyframe with a translation direction, compared with the motion capture.
TEST(VisualOdometry, ForwardMotionGetsTheGroundTruthDirection) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "tum_fr3_office");
  auto pairs = ReadRelPosePairs(dir / "pairs_with_gt.txt");
  Pipeline p("sift", 2000);
  VisualOdometry vo({}, TumCamera(), *p.extractor, *p.matcher);
  // Pairs 1..4 chain five images with baselines of 0.32-0.41 m (pair 0's
  // 0.14 m gives a derotated parallax below the 6 px threshold).
  const int first = 1, steps = 4;
  for (int i = 0; i <= steps; ++i) {
    if (i > 1) ASSERT_EQ(pairs[first + i - 1].name0, pairs[first + i - 2].name1);
    const std::string& name = i == 0 ? pairs[first].name0 : pairs[first + i - 1].name1;
    vo.AddFrame(i, i * 1.0, LoadTum(dir, name));
  }
  auto frames = vo.Finish();
  ASSERT_EQ(frames.size(), static_cast<size_t>(steps + 1));
  for (int i = 1; i <= steps; ++i) {
    const VoFrame& f = frames[i];
    SCOPED_TRACE("frame " + std::to_string(i));
    ASSERT_EQ(f.diagnostics.status, FrameStatus::kOk)
        << "parallax " << f.diagnostics.parallax_px << " px, matches " << f.diagnostics.matches << ", inliers "
        << f.diagnostics.inliers;
    ASSERT_TRUE(f.motion.translation_valid);
    EXPECT_EQ(f.diagnostics.keyframe, i - 1);
    const RelPosePair& gt = pairs[first + i - 1];
    Eigen::Vector3d position = -(gt.R1_from_0.transpose() * gt.t1_from_0);  // camera i in camera i-1
    double err_deg = geometry::AngleBetween(f.motion.direction_in_prev, position) * 180 / 3.14159265;
    EXPECT_LT(err_deg, 15.0);  // unfolded: the forward/backward sign must be right
    EXPECT_LT(AngleDeg(f.motion.prev_R_curr, gt.R1_from_0.transpose()), 3.0);  // SIFT 2000 + E: ~2 deg worst here
    EXPECT_NEAR(f.motion.direction_in_prev.norm(), 1.0, 1e-9);
    // One unit of trajectory per second of valid translation.
    EXPECT_NEAR((f.world_from_cam.translation() - frames[i - 1].world_from_cam.translation()).norm(), 1.0, 1e-9);
  }
  // Finish hands the frames over; a second call has nothing left to fuse or return.
  EXPECT_TRUE(vo.Finish().empty());
}

TEST(VisualOdometry, BlankFramesFailWithoutInventingMotion) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "tum_fr3_office");
  cv::Mat base = LoadTum(dir, testing::kTumImage);
  Pipeline p;
  VisualOdometry vo({}, TumCamera(), *p.extractor, *p.matcher);
  cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(90));
  for (int i = 0; i < 3; ++i) vo.AddFrame(i, i / 30.0, blank);
  vo.AddFrame(3, 3 / 30.0, cv::Mat());
  for (int i = 4; i < 8; ++i) vo.AddFrame(i, i / 30.0, base);
  vo.AddFrame(8, 8 / 30.0, blank);
  vo.AddFrame(9, 9 / 30.0, base);
  auto frames = vo.Finish();
  ASSERT_EQ(frames.size(), 10u);
  for (int i : {0, 1, 2, 3, 4, 8}) {  // 4: first image after blanks has no keyframe to relate to
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(frames[i].diagnostics.status, FrameStatus::kFailed);
    EXPECT_FALSE(frames[i].motion.rotation_valid);
    EXPECT_FALSE(frames[i].motion.translation_valid);
  }
  EXPECT_EQ(frames[5].diagnostics.status, FrameStatus::kLowParallax);
  EXPECT_TRUE(frames[5].motion.rotation_valid);
  EXPECT_EQ(frames[5].diagnostics.keyframe, 4);
  EXPECT_EQ(frames[9].diagnostics.status, FrameStatus::kFailed);  // blank frame 8 could not be a keyframe
}

// frame_stride 4: only every 4th frame (and the last) is extracted and
// matched; the frames between get slerped rotations that still follow the
// turning head, and say that they were not measured.
TEST(VisualOdometry, FrameStrideInterpolatesRotationBetweenMeasuredFrames) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "tum_fr3_office");
  cv::Mat base = LoadTum(dir, testing::kTumImage);
  Pipeline p;
  VoOptions options;
  options.frame_stride = 4;
  VisualOdometry vo(options, TumCamera(), *p.extractor, *p.matcher);
  const int n = 31;  // ends two frames after the measured frame 28: Finish measures frame 30
  std::vector<Eigen::Matrix3d> R_i_from_0;
  for (int i = 0; i < n; ++i) {
    double yaw = 0.6 * i * 3.14159265 / 180, pitch = 0.1 * i * 3.14159265 / 180;
    Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX())).toRotationMatrix();
    R_i_from_0.push_back(R);
    vo.AddFrame(i, i / 30.0, Rotated(base, TumCamera(), R));
  }
  EXPECT_EQ(vo.GetTimings().frames, n);
  auto frames = vo.Finish();
  ASSERT_EQ(frames.size(), static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const VoFrame& f = frames[i];
    SCOPED_TRACE("frame " + std::to_string(i));
    const bool measured = i % 4 == 0 || i == n - 1;
    EXPECT_EQ(f.diagnostics.measured, measured);
    EXPECT_EQ(f.diagnostics.keypoints > 0, measured);
    EXPECT_NE(f.diagnostics.status, FrameStatus::kFailed);
    EXPECT_NE(f.diagnostics.status, FrameStatus::kOk);
    EXPECT_TRUE(f.motion.rotation_valid);
    EXPECT_FALSE(f.motion.translation_valid);
    if (i == 0) continue;
    EXPECT_LT(AngleDeg(f.world_from_cam.rotation(), R_i_from_0[i].transpose()), 0.15);
    Eigen::Matrix3d truth = R_i_from_0[i - 1] * R_i_from_0[i].transpose();
    EXPECT_LT(AngleDeg(f.motion.prev_R_curr, truth), 0.08);
  }
  EXPECT_EQ(frames[16].diagnostics.status, FrameStatus::kPureRotation);  // the gap closed at measured frame 16
}

// Skipped frames before a failed measurement are failed too: nothing brackets them.
TEST(VisualOdometry, FrameStrideNeverInterpolatesAcrossAFailure) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "tum_fr3_office");
  cv::Mat base = LoadTum(dir, testing::kTumImage);
  cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(90));
  Pipeline p;
  VoOptions options;
  options.frame_stride = 4;
  VisualOdometry vo(options, TumCamera(), *p.extractor, *p.matcher);
  for (int i = 0; i < 4; ++i) vo.AddFrame(i, i / 30.0, base);
  vo.AddFrame(4, 4 / 30.0, blank);                             // measured: fails
  for (int i = 5; i < 10; ++i) vo.AddFrame(i, i / 30.0, base);  // 5 restarts the keyframe, 9 measured
  auto frames = vo.Finish();
  ASSERT_EQ(frames.size(), 10u);
  for (int i = 1; i <= 4; ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(frames[i].diagnostics.status, FrameStatus::kFailed);
    EXPECT_FALSE(frames[i].motion.rotation_valid);
    EXPECT_EQ(frames[i].diagnostics.measured, i == 4);
  }
  EXPECT_EQ(frames[4].index, 4);
  EXPECT_EQ(frames[5].diagnostics.status, FrameStatus::kFailed);  // no keyframe to relate it to
  for (int i = 6; i < 10; ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(frames[i].index, i);
    EXPECT_EQ(frames[i].diagnostics.measured, i == 9);
    EXPECT_TRUE(frames[i].motion.rotation_valid);
    EXPECT_LT(geometry::RotationAngle(frames[i].motion.prev_R_curr) * 180 / 3.14159265, 0.05);
  }
}

TEST(VisualOdometry, WrongFrameSizeIsAnError) {
  Pipeline p;
  VisualOdometry vo({}, TumCamera(), *p.extractor, *p.matcher);
  EXPECT_THROW(vo.AddFrame(0, 0, cv::Mat(100, 100, CV_8UC1)), Error);
}

TEST(InspectPair, ReportsMatchesInliersAndPose) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "tum_fr3_office");
  auto pairs = ReadRelPosePairs(dir / "pairs_with_gt.txt");
  Pipeline p("sift", 2000);
  const RelPosePair& gt = pairs[1];
  PairInspection r = InspectPair({}, TumCamera(), *p.extractor, *p.matcher, LoadTum(dir, gt.name0),
                                 LoadTum(dir, gt.name1));
  EXPECT_EQ(r.status, FrameStatus::kOk);
  EXPECT_EQ(r.inlier.size(), r.matches.size());
  EXPECT_GT(std::count(r.inlier.begin(), r.inlier.end(), 1), 100);
  EXPECT_GT(r.parallax_px, 6.0);
  EXPECT_LT(geometry::AngleBetween(r.t1_from_0, gt.t1_from_0) * 180 / 3.14159265, 15.0);
  cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(0));
  EXPECT_EQ(InspectPair({}, TumCamera(), *p.extractor, *p.matcher, blank, blank).status, FrameStatus::kFailed);
}

}  // namespace
}  // namespace egonav::vo

namespace egonav::vo {
namespace {

TEST(VoOptions, AutoFrameStrideMeasuresAtAbout30Hz) {
  EXPECT_EQ(AutoFrameStride(60), 2);
  EXPECT_EQ(AutoFrameStride(59.94), 2);
  EXPECT_EQ(AutoFrameStride(120), 4);
  EXPECT_EQ(AutoFrameStride(30), 1);
  EXPECT_EQ(AutoFrameStride(29.97), 1);
  EXPECT_EQ(AutoFrameStride(24), 1);
  EXPECT_EQ(AutoFrameStride(0), 1);  // unknown rate: every frame
  VoOptions o;
  EXPECT_EQ(o.frame_stride, 0);
  EXPECT_EQ(WithResolvedFrameStride(o, 60).frame_stride, 2);
  o.frame_stride = 3;
  EXPECT_EQ(WithResolvedFrameStride(o, 60).frame_stride, 3);  // an explicit stride is kept
  // At most 0.25 s between measurements: turns and stops in between would be invented.
  o.frame_stride = 15;
  EXPECT_EQ(WithResolvedFrameStride(o, 60).frame_stride, 15);
  o.frame_stride = 16;
  EXPECT_EQ(egonav::testing::ErrorOf([&] { WithResolvedFrameStride(o, 60); }),
            "vo options: field 'frame_stride' must measure at least every 0.25 s (at most 15 frames at 60 fps); "
            "16 frames is 0.27 s");
  o.frame_stride = -1;
  EXPECT_THROW(o.Check(), Error);
  // +inf passes "> 0" but would be saved as null, into a session that cannot be read back.
  VoOptions infinite;
  infinite.min_parallax_px = std::numeric_limits<double>::infinity();
  EXPECT_EQ(egonav::testing::ErrorOf([&] { infinite.Check(); }),
            "vo options: field 'min_parallax_px' must be a finite number");
}

}  // namespace
}  // namespace egonav::vo
