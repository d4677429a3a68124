// The tracking refinement (VoOptions::track_refine) measured where it
// matters: ORB directions on frames rendered by core/sim along a known walk.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/geometry/camera.h"
#include "core/geometry/rotation.h"
#include "core/sim/renderer.h"
#include "core/sim/scene.h"
#include "core/vo/visual_odometry.h"
#include "tests/vo/vo_test_support.h"

namespace egonav::vo {
namespace {

constexpr double kPi = std::numbers::pi;

// A hand-held walk along +x: 0.65 m/s, 1.3 m up, 12 deg down, the phone
// swaying 3 cm sideways and yawing 3 deg at the 1 Hz stride (world z up,
// camera optical frame x right, y down, z forward).
Eigen::Isometry3d WalkPose(double t_s) {
  const double sway = 2 * kPi * 1.0 * t_s;
  const double yaw = 3 * kPi / 180 * std::sin(sway + 0.8), pitch = 12 * kPi / 180;
  const Eigen::Vector3d forward(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), -std::sin(pitch));
  const Eigen::Vector3d right(std::sin(yaw), -std::cos(yaw), 0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = right;
  pose.linear().col(1) = forward.cross(right);
  pose.linear().col(2) = forward;
  pose.translation() = Eigen::Vector3d(0.65 * t_s, 0.03 * std::sin(sway), 1.3);
  return pose;
}

// Runs ORB VO over the rendered frames; per keyframe interval with a
// direction, its angle (keyframe to closing frame, in the keyframe's camera)
// to the walk's, degrees.
std::vector<double> DirectionErrorsDeg(const std::vector<cv::Mat>& frames, const std::vector<double>& t_s,
                      const geometry::CameraIntrinsics& camera, bool track_refine) {
  testing::Pipeline p("orb", 2000);
  VoOptions options;
  options.track_refine = track_refine;
  VisualOdometry vo(options, camera, *p.extractor, *p.matcher);
  for (size_t i = 0; i < frames.size(); ++i) vo.AddFrame(static_cast<int64_t>(i), t_s[i], frames[i]);
  const std::vector<VoFrame> out = vo.Finish();
  std::vector<double> errors;
  for (size_t i = 1; i + 1 < out.size(); ++i) {
    const bool closes = out[i + 1].diagnostics.keyframe == static_cast<int64_t>(i);
    if (!closes || !out[i].motion.translation_valid) continue;
    const size_t kf = static_cast<size_t>(out[i].diagnostics.keyframe);
    const Eigen::Vector3d measured = out[kf].world_from_cam.rotation().transpose() *
                                     (out[i].world_from_cam.translation() - out[kf].world_from_cam.translation());
    const Eigen::Isometry3d a = WalkPose(t_s[kf]), b = WalkPose(t_s[i]);
    const Eigen::Vector3d truth = a.linear().transpose() * (b.translation() - a.translation());
    errors.push_back(geometry::AngleBetween(measured, truth) * 180 / kPi);
  }
  return errors;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

TEST(TrackingRefinement, SharpensOrbDirectionsOnARenderedWalk) {
  const geometry::CameraIntrinsics camera = geometry::CameraFromLongSideFov(640, 360, 67);
  std::vector<Eigen::Vector3d> path;
  for (double t = 0; t <= 4; t += 0.5) path.push_back(WalkPose(t).translation());
  path.push_back(Eigen::Vector3d(4, 0, 0));  // room ahead of the walk
  const sim::Scene scene = sim::BuildRoomScene(path, {});
  constexpr double kFps = 30, kDurationS = 4;
  std::vector<cv::Mat> frames;
  std::vector<double> t_s;
  for (int i = 0; i < kFps * kDurationS; ++i) {
    t_s.push_back(i / kFps);
    cv::Mat bgr, gray;
    sim::RenderFrame(scene, camera, WalkPose(t_s.back()), bgr);
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    frames.push_back(gray);
  }
  const std::vector<double> plain = DirectionErrorsDeg(frames, t_s, camera, false);
  const std::vector<double> refined = DirectionErrorsDeg(frames, t_s, camera, true);
  ASSERT_GE(plain.size(), 6u);
  ASSERT_GE(refined.size(), 6u);
  const double plain_deg = Median(plain), refined_deg = Median(refined);
  std::printf("interval direction error, median: %.2f deg detected positions, %.2f deg tracked (%zu, %zu intervals)\n",
              plain_deg, refined_deg, plain.size(), refined.size());
  EXPECT_LT(refined_deg, 0.75 * plain_deg);
}

}  // namespace
}  // namespace egonav::vo
