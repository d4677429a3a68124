// The renderer against the camera model: rays through pixels land where the
// intrinsics say, fruits appear where their projected centres are, images are
// deterministic and independent of the thread count, and rich enough in
// texture for feature detectors.
#include <cmath>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/geometry/camera.h"
#include "core/geometry/rotation.h"
#include "core/sim/renderer.h"
#include "core/sim/scene.h"
#include "core/sim/simulate.h"
#include "core/util/error.h"

namespace egonav::sim {
namespace {

std::vector<Eigen::Vector3d> StraightPath() {
  std::vector<Eigen::Vector3d> path;
  for (int i = 0; i <= 40; ++i) {
    const double x = 0.05 * i;
    path.emplace_back(x, 0, 1.6);
    path.emplace_back(x, 0, 0);
  }
  return path;
}

SceneOptions SmallScene(uint64_t seed = 1) {
  SceneOptions o;
  o.texture_seed = seed;
  o.texels_per_m = 60;
  return o;
}

// world_from_cam for a camera at `pos` looking at `target` (z-up world, level roll).
Eigen::Isometry3d LookAt(const Eigen::Vector3d& pos, const Eigen::Vector3d& target) {
  Eigen::Vector3d z = (target - pos).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();  // right
  Eigen::Vector3d y = z.cross(x);                                       // down
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = pos;
  return T;
}

Eigen::Vector2d Project(const geometry::CameraIntrinsics& cam, const Eigen::Isometry3d& world_from_cam,
                        const Eigen::Vector3d& p_world) {
  Eigen::Vector3d p = world_from_cam.inverse() * p_world;
  return {cam.fx * p.x() / p.z() + cam.cx, cam.fy * p.y() / p.z() + cam.cy};
}

TEST(Scene, RoomContainsThePathAndFurnitureKeepsClear) {
  SceneOptions o = SmallScene();
  Scene scene = BuildRoomScene(StraightPath(), o);
  EXPECT_LE(scene.room.min[0], -o.room_margin_m + 1e-4);
  EXPECT_GE(scene.room.max[0], 2.0 + o.room_margin_m - 1e-4);
  EXPECT_LE(scene.room.min[1], -o.room_margin_m + 1e-4);
  EXPECT_GE(scene.room.max[1], o.room_margin_m - 1e-4);
  EXPECT_GE(scene.room.max[0] - scene.room.min[0], o.min_room_size_m - 1e-4);
  EXPECT_GE(scene.room.max[2], 2.1);
  EXPECT_GT(scene.boxes.size(), 6u);
  for (const Box& b : scene.boxes)
    for (const Eigen::Vector3d& p : StraightPath()) {
      double dx = std::max({b.min[0] - p.x(), 0.0, p.x() - b.max[0]});
      double dy = std::max({b.min[1] - p.y(), 0.0, p.y() - b.max[1]});
      ASSERT_GE(std::hypot(dx, dy), o.path_clearance_m - 1e-4) << b.kind;
    }
  ASSERT_EQ(scene.goals.size(), 3u);
  ASSERT_EQ(scene.spheres.size(), 3u);
  std::set<std::string> fruits;
  for (const GoalSpot& g : scene.goals) fruits.insert(g.fruit);
  EXPECT_EQ(fruits, (std::set<std::string>{"red_apple", "green_apple", "orange"}));

  o.orange = false;
  Scene no_orange = BuildRoomScene(StraightPath(), o);
  EXPECT_EQ(no_orange.spheres.size(), 2u);
  EXPECT_EQ(no_orange.goals.size(), 3u);
}

TEST(Renderer, PixelRaysFollowTheIntrinsics) {
  Scene scene = BuildRoomScene(StraightPath(), SmallScene());
  auto cam = geometry::CameraFromHorizontalFov(640, 360, geometry::kPhoneMainCameraHfovDeg);
  Eigen::Isometry3d T = LookAt({0.5, 0.2, 1.6}, {3.0, -0.5, 0.3});
  for (double u : {3.0, 100.0, 320.0, 500.0, 636.0})
    for (double v : {2.0, 90.0, 180.0, 300.0, 357.0}) {
      RayHit hit = CastPixelRay(scene, cam, T, u, v);
      ASSERT_GT(hit.distance_m, 0.05);
      Eigen::Vector2d px = Project(cam, T, hit.point);
      EXPECT_NEAR(px.x(), u, 1e-2);
      EXPECT_NEAR(px.y(), v, 1e-2);
      if (hit.room_face == 4) EXPECT_NEAR(hit.point.z(), 0.0, 1e-4);  // floor
      // Every hit lies inside the room.
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(hit.point[a], scene.room.min[a] - 1e-3);
        EXPECT_LE(hit.point[a], scene.room.max[a] + 1e-3);
      }
    }
  // Straight down from 1.6 m hits the floor 1.6 m below.
  Eigen::Isometry3d down = LookAt({1.0, 0.0, 1.6}, {1.0001, 0.0, 0.0});
  RayHit floor = CastPixelRay(scene, cam, down, cam.cx, cam.cy);
  EXPECT_EQ(floor.room_face, 4);
  EXPECT_NEAR(floor.distance_m, 1.6, 1e-3);
}

TEST(Renderer, FruitsAppearWhereTheirCentresProject) {
  Scene scene = BuildRoomScene(StraightPath(), SmallScene(3));
  auto cam = geometry::CameraFromHorizontalFov(640, 360, geometry::kPhoneMainCameraHfovDeg);
  for (size_t i = 0; i < scene.spheres.size(); ++i) {
    const Sphere& s = scene.spheres[i];
    Eigen::Vector3d c(s.centre[0], s.centre[1], s.centre[2]);
    // Stand 1 m from the fruit, towards the room centre, at eye height, looking
    // a little to the side of the fruit so it is off the image centre.
    Eigen::Vector3d centre(0.5 * (scene.room.min[0] + scene.room.max[0]), 0.5 * (scene.room.min[1] + scene.room.max[1]), 0);
    Eigen::Vector3d dir = (centre - c);
    dir.z() = 0;
    dir.normalize();
    Eigen::Vector3d eye = c + 1.0 * dir;
    eye.z() = 1.5;
    Eigen::Isometry3d T = LookAt(eye, c + Eigen::Vector3d(dir.y(), -dir.x(), 0) * 0.15);
    Eigen::Vector2d px = Project(cam, T, c);
    ASSERT_TRUE(px.x() > 20 && px.x() < 620 && px.y() > 20 && px.y() < 340) << px.transpose();
    RayHit hit = CastPixelRay(scene, cam, T, px.x(), px.y());
    EXPECT_EQ(hit.sphere, static_cast<int>(i)) << s.name;
    cv::Mat img;
    RenderFrame(scene, cam, T, img);
    cv::Vec3b bgr = img.at<cv::Vec3b>(static_cast<int>(std::lround(px.y())), static_cast<int>(std::lround(px.x())));
    const int b = bgr[0], g = bgr[1], r = bgr[2];
    if (s.name == "red_apple") { EXPECT_GT(r, g + 30); EXPECT_GT(r, b + 30); }
    if (s.name == "green_apple") { EXPECT_GT(g, b + 30); EXPECT_GT(g, r - 40); }
    if (s.name == "orange") { EXPECT_GT(r, b + 60); EXPECT_GT(g, b + 10); EXPECT_GT(r, g); }
    // The apparent radius: f * R / distance (the camera is ~1.15 m away).
    const double dist = (T.inverse() * c).norm();
    const double radius_px = cam.fx * s.radius / dist;
    Eigen::Vector3d right = T.rotation().col(0);
    Eigen::Vector2d edge_in = Project(cam, T, c + 0.8 * s.radius * right);
    Eigen::Vector2d edge_out = Project(cam, T, c + 1.25 * s.radius * right);
    EXPECT_EQ(CastPixelRay(scene, cam, T, edge_in.x(), edge_in.y()).sphere, static_cast<int>(i));
    EXPECT_NE(CastPixelRay(scene, cam, T, edge_out.x(), edge_out.y()).sphere, static_cast<int>(i));
    EXPECT_NEAR((edge_in - px).norm(), 0.8 * radius_px, 0.1 * radius_px);
  }
}

TEST(Renderer, DeterministicAndIndependentOfThreads) {
  Scene a = BuildRoomScene(StraightPath(), SmallScene(5), 2);
  Scene b = BuildRoomScene(StraightPath(), SmallScene(5), 1);
  auto cam = geometry::CameraFromHorizontalFov(320, 180, geometry::kPhoneMainCameraHfovDeg);
  Eigen::Isometry3d T = LookAt({0.3, 0.1, 1.6}, {3.0, 1.0, 1.0});
  cv::Mat one, two, three;
  RenderOptions r1;
  r1.threads = 1;
  RenderFrame(a, cam, T, one, r1);
  RenderFrame(b, cam, T, two);  // scene painted on 1 thread, rendered on 2
  EXPECT_EQ(cv::norm(one, two, cv::NORM_INF), 0.0);
  Scene c = BuildRoomScene(StraightPath(), SmallScene(6));
  RenderFrame(c, cam, T, three);
  EXPECT_GT(cv::norm(one, three, cv::NORM_L1) / one.total(), 10.0);
  RenderOptions ss;
  ss.supersampling = 2;
  cv::Mat smooth;
  RenderFrame(a, cam, T, smooth, ss);
  // Supersampling changes edges but not the picture.
  EXPECT_LT(cv::norm(one, smooth, cv::NORM_L1) / one.total(), 12.0);
}

TEST(Renderer, FramesAreRichInFeatures) {
  Scene scene = BuildRoomScene(StraightPath(), SmallScene(2));
  auto cam = geometry::CameraFromHorizontalFov(640, 360, geometry::kPhoneMainCameraHfovDeg);
  int views = 0;
  for (double yaw : {0.0, 1.6, 3.1, 4.7}) {
    Eigen::Vector3d eye(1.0, 0.0, 1.6);
    Eigen::Isometry3d T = LookAt(eye, eye + Eigen::Vector3d(std::cos(yaw), std::sin(yaw), -0.25));
    cv::Mat img, gray;
    RenderFrame(scene, cam, T, img);
    cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
    std::vector<cv::KeyPoint> kps;
    cv::ORB::create(1000)->detect(gray, kps);
    int quadrants[4] = {0, 0, 0, 0};
    for (const auto& k : kps) quadrants[(k.pt.x > 320 ? 1 : 0) + (k.pt.y > 180 ? 2 : 0)]++;
    int covered = 0;
    for (int q : quadrants) covered += q >= 20;
    EXPECT_GT(kps.size(), 300u) << "yaw " << yaw;
    EXPECT_GE(covered, 3) << "yaw " << yaw;
    ++views;
  }
  EXPECT_EQ(views, 4);
}

TEST(Renderer, ConsecutiveWalkFramesMatchWithGeometricInliers) {
  // What VO needs: features that survive a frame of walking and agree with
  // one essential matrix.
  SimOptions o;
  o.duration_s = 6;
  o.width = 640;
  o.height = 360;
  o.scene.texels_per_m = 80;
  o.seed = 4;
  WalkPlan plan = PlanWalk(o);
  auto cam = o.Camera();
  int checked = 0;
  for (size_t k : {90u, 200u, 300u}) {
    cv::Mat a, b, ga, gb;
    RenderFrame(plan.scene, cam, plan.frames[k].world_from_cam, a);
    RenderFrame(plan.scene, cam, plan.frames[k + 2].world_from_cam, b);
    cv::cvtColor(a, ga, cv::COLOR_BGR2GRAY);
    cv::cvtColor(b, gb, cv::COLOR_BGR2GRAY);
    auto orb = cv::ORB::create(1500);
    std::vector<cv::KeyPoint> ka, kb;
    cv::Mat da, db;
    orb->detectAndCompute(ga, cv::noArray(), ka, da);
    orb->detectAndCompute(gb, cv::noArray(), kb, db);
    std::vector<cv::DMatch> matches;
    cv::BFMatcher(cv::NORM_HAMMING, true).match(da, db, matches);
    std::vector<cv::Point2f> pa, pb;
    for (const auto& m : matches) {
      pa.push_back(ka[m.queryIdx].pt);
      pb.push_back(kb[m.trainIdx].pt);
    }
    ASSERT_GT(pa.size(), 100u) << "frame " << k;
    cv::Mat mask;
    cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
    cv::findEssentialMat(pa, pb, cv::Mat(K), cv::RANSAC, 0.999, 1.0, mask);
    std::printf("frames %zu/%zu: %zu ORB matches, %d essential-matrix inliers\n", k, k + 2, pa.size(), cv::countNonZero(mask));
    EXPECT_GT(cv::countNonZero(mask), 400) << "frame " << k;
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

TEST(Renderer, RejectsDistortedCameras) {
  Scene scene = BuildRoomScene(StraightPath(), SmallScene());
  auto cam = geometry::CameraFromHorizontalFov(64, 36, 60);
  cam.distortion = {0.1, 0, 0, 0, 0};
  cv::Mat img;
  EXPECT_THROW(RenderFrame(scene, cam, Eigen::Isometry3d::Identity(), img), Error);
}

}  // namespace
}  // namespace egonav::sim
