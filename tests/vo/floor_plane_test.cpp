#include "core/vo/floor_plane.h"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace egonav::vo {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// Points of a camera `height` above a floor, pitched down and rolled, in its
// optical frame: floor points 1.5-6 height units ahead, with noise, plus a
// wall and a table top (a second, smaller horizontal plane).
std::vector<Eigen::Vector3d> Scene(double height, double pitch_down_deg, double roll_deg, int floor_points,
                                   Eigen::Vector3d* up_in_camera) {
  // World: x forward, y left, z up; camera at (0, 0, height).
  const Eigen::Matrix3d level = (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();  // world_R_cam
  const Eigen::Matrix3d world_R_cam = level * Eigen::AngleAxisd(-pitch_down_deg * kDeg, Eigen::Vector3d::UnitX()) *
                                      Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitZ());
  *up_in_camera = world_R_cam.transpose() * Eigen::Vector3d::UnitZ();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ahead(1.5, 6), side(-2, 2), unit(0, 1);
  std::normal_distribution<double> noise(0, 0.004 * height);
  std::vector<Eigen::Vector3d> points;
  const auto add = [&](const Eigen::Vector3d& world) {
    Eigen::Vector3d cam = world_R_cam.transpose() * (world - Eigen::Vector3d(0, 0, height));
    points.push_back(cam + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  };
  for (int i = 0; i < floor_points; ++i) add({ahead(rng) * height, side(rng) * height, 0});
  for (int i = 0; i < 60; ++i) add({6 * height, side(rng) * height, 2 * height * unit(rng)});        // wall
  for (int i = 0; i < 15; ++i) add({(2 + unit(rng)) * height, -height * unit(rng), 0.55 * height});  // table
  return points;
}

TEST(FitFloor, FindsTheCameraHeightOverTheFloor) {
  for (const auto& [pitch, roll] : {std::pair{12.0, 0.0}, std::pair{25.0, -6.0}, std::pair{3.0, 9.0}}) {
    SCOPED_TRACE("pitch " + std::to_string(pitch) + " roll " + std::to_string(roll));
    Eigen::Vector3d up;
    const std::vector<Eigen::Vector3d> points = Scene(2.7, pitch, roll, 80, &up);
    const FloorFit fit = FitFloor(points, {});
    ASSERT_TRUE(fit.valid);
    EXPECT_NEAR(fit.height, 2.7, 0.03 * 2.7);
    EXPECT_GE(fit.points, 70);
    EXPECT_LT(std::acos(std::min(1.0, fit.up.dot(up))) / kDeg, 2.0);
  }
}

TEST(FitFloor, TooFewPointsOnAPlaneIsNoFloor) {
  Eigen::Vector3d up;
  const FloorFit fit = FitFloor(Scene(1.3, 12, 0, 12, &up), {});
  EXPECT_FALSE(fit.valid) << "the wall's or the table's points are not a floor either: " << fit.points;
  EXPECT_FALSE(FitFloor({}, {}).valid);
}

}  // namespace
}  // namespace egonav::vo
