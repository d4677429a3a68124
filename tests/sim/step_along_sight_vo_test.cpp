// VO on rendered frames of a step straight back along the line of sight, in
// front of a far wall: the points in the middle of the view barely move, so
// the median derotated parallax looks like standing still, while the floor
// at the bottom of the view moves several pixels. VO must find the step
// (VoOptions::static_parallax_tail_px) instead of calling it stationary.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/features/features.h"
#include "core/geometry/rotation.h"
#include "core/sim/renderer.h"
#include "core/sim/scene.h"
#include "core/vo/visual_odometry.h"

namespace egonav::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// world_from_cam for a camera at `pos` looking along +x turned left by
// `yaw_deg`, pitched down by `pitch_down_deg`.
Eigen::Isometry3d LookingAlongX(const Eigen::Vector3d& pos, double yaw_deg, double pitch_down_deg) {
  // Camera axes in the world: x right (-y), y down (-z), z forward (+x).
  const Eigen::Matrix3d level = (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_deg * kPi / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix() * level *
               Eigen::AngleAxisd(-pitch_down_deg * kPi / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = pos;
  return T;
}

// `n` frames at 60 fps (31: one keyframe gap of 0.5 s) of a camera 1.6 m up,
// 4.5 m from the far wall, stepping back `step_m` along its line of sight
// (forward when negative) while turning left by `yaw_deg`.
std::vector<vo::VoFrame> RunStepBack(double step_m, double yaw_deg, const vo::VoOptions& options, int n = 31) {
  std::vector<Eigen::Vector3d> path;
  for (double x = 0; x <= 4.0; x += 0.5) path.emplace_back(x, 0, 0);
  SceneOptions scene_options;
  scene_options.texels_per_m = 120;
  const Scene scene = BuildRoomScene(path, scene_options);

  geometry::CameraIntrinsics camera;
  camera.width = 640;
  camera.height = 360;
  camera.fx = camera.fy = 500;
  camera.cx = 319.5;
  camera.cy = 179.5;
  features::ExtractorOptions eo;
  eo.type = "orb";
  eo.max_keypoints = 2000;
  auto extractor = features::CreateClassicalExtractor(eo);
  auto matcher = features::CreateClassicalMatcher({});
  vo::VisualOdometry vo(options, camera, *extractor, *matcher);

  cv::Mat bgr, gray;
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    RenderFrame(scene, camera, LookingAlongX({1.0 - step_m * s, 0, 1.6}, yaw_deg * s, 12), bgr);
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    vo.AddFrame(i, i / 60.0, gray);
  }
  return vo.Finish();
}

TEST(StepAlongTheLineOfSight, IsAStepNotStandingStill) {
  const std::vector<vo::VoFrame> frames = RunStepBack(0.10, 0, {});
  ASSERT_EQ(frames.size(), 31u);
  const vo::VoFrame& last = frames.back();
  EXPECT_LT(last.diagnostics.parallax_px, vo::VoOptions{}.static_parallax_px)
      << "the median must look static for this test to test anything";
  ASSERT_EQ(last.diagnostics.status, vo::FrameStatus::kOk) << "parallax " << last.diagnostics.parallax_px;
  ASSERT_TRUE(last.motion.translation_valid);
  // Backward along the line of sight: -z in the camera's frame.
  EXPECT_LT(last.motion.direction_in_prev.z(), -0.9) << last.motion.direction_in_prev.transpose();
}

TEST(StepAlongTheLineOfSight, WithoutTheEdgeTestLooksStationary) {
  vo::VoOptions options;
  options.static_parallax_tail_px = 0;
  const std::vector<vo::VoFrame> frames = RunStepBack(0.10, 0, options);
  ASSERT_EQ(frames.size(), 31u);
  EXPECT_EQ(frames.back().diagnostics.status, vo::FrameStatus::kStationary);
  EXPECT_FALSE(frames.back().motion.translation_valid);
}

// A turn of the head on the spot moves the near floor too, but rotation explains it all.
TEST(StepAlongTheLineOfSight, TurningOnTheSpotStaysPureRotation) {
  const std::vector<vo::VoFrame> frames = RunStepBack(0.0, 8, {});
  ASSERT_EQ(frames.size(), 31u);
  for (size_t i = 1; i < frames.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(frames[i].diagnostics.status, vo::FrameStatus::kPureRotation);
    EXPECT_FALSE(frames[i].motion.translation_valid);
  }
}

// A video that ends inside a keyframe interval of at least half a gap: its
// last frame is classified as at the end of a gap, so a camera that stands
// still to the end is stationary (it had been low_parallax, its speed held
// from the walk before), while a walk to the end is not mistaken for one.
TEST(VideoEnd, AWalkToTheLastFrameIsNotStandingStill) {
  const std::vector<vo::VoFrame> frames = RunStepBack(-0.15, 0, {}, 22);  // 0.35 s: 70 % of a gap
  ASSERT_EQ(frames.size(), 22u);
  for (const vo::VoFrame& f : frames) EXPECT_EQ(f.diagnostics.keyframe, 0) << "frame " << f.index;
  const vo::VoFrame& last = frames.back();
  EXPECT_LT(last.diagnostics.parallax_px, vo::VoOptions{}.min_parallax_px) << "no keyframe may close before the end";
  EXPECT_EQ(last.diagnostics.status, vo::FrameStatus::kLowParallax) << "parallax " << last.diagnostics.parallax_px;
  EXPECT_FALSE(last.motion.stationary);
  EXPECT_FALSE(last.motion.translation_valid);
}

TEST(VideoEnd, StandingStillToTheLastFrameIsStationary) {
  const std::vector<vo::VoFrame> frames = RunStepBack(0.0, 0, {}, 22);
  ASSERT_EQ(frames.size(), 22u);
  for (size_t i = 1; i < frames.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(frames[i].diagnostics.status, vo::FrameStatus::kStationary);
    EXPECT_TRUE(frames[i].motion.stationary);
  }
}

// Under half a gap after the last keyframe says too little either way.
TEST(VideoEnd, AShortTailStaysLowParallax) {
  const std::vector<vo::VoFrame> frames = RunStepBack(0.0, 0, {}, 31 + 10);
  ASSERT_EQ(frames.size(), 41u);
  EXPECT_EQ(frames[30].diagnostics.status, vo::FrameStatus::kStationary);
  for (size_t i = 31; i < frames.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(frames[i].diagnostics.status, vo::FrameStatus::kLowParallax);
    EXPECT_FALSE(frames[i].motion.stationary);
  }
}

}  // namespace
}  // namespace egonav::sim
