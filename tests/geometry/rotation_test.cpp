#include "core/geometry/rotation.h"

#include <cmath>

#include "core/geometry/relative_motion.h"
#include "tests/test_support.h"

namespace egonav::geometry {
namespace {

TEST(Rotation, LevelCameraAxesMapToRobotAxes) {
  Eigen::Matrix3d R = RobotFromOpticalLevel();
  EXPECT_TRUE((R * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));   // forward
  EXPECT_TRUE((R * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY()));  // right
  EXPECT_TRUE((R * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ()));  // down
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(Rotation, PitchedCameraOpticalAxisPointsDown) {
  Eigen::Matrix3d R = RobotFromCamera(20.0 * M_PI / 180, 0.0);
  Eigen::Vector3d axis = R * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(axis.x(), std::cos(20.0 * M_PI / 180), 1e-12);
  EXPECT_NEAR(axis.z(), -std::sin(20.0 * M_PI / 180), 1e-12);
}

TEST(Rotation, YawOfLeftTurnIsPositiveAndDropsPitchRoll) {
  double yaw = 0.1;
  Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(YawOf(Rz), yaw, 1e-12);
  // Small pitch and roll on top barely change the extracted yaw.
  Eigen::Matrix3d tilted = Rz * Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                           Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(YawOf(tilted), yaw, 1e-3);
}

TEST(Rotation, CameraLeftTurnIsPositiveYawInRobotFrame) {
  // A camera turning left rotates about its -y (up) axis.
  Eigen::Matrix3d prev_R_curr = Eigen::AngleAxisd(0.05, -Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Matrix3d M = RobotFromOpticalLevel();
  EXPECT_NEAR(YawOf(M * prev_R_curr * M.transpose()), 0.05, 1e-12);
}

TEST(Rotation, AnglesAndProjection) {
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(RotationAngle(R), 0.3, 1e-9);
  EXPECT_NEAR(AngleBetween(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()), M_PI / 2, 1e-12);
  Eigen::Matrix3d noisy = R;
  noisy(0, 1) += 1e-3;
  EXPECT_TRUE(ProjectToRotation(noisy).isApprox(R, 1e-3));
  EXPECT_NEAR(ProjectToRotation(noisy).determinant(), 1.0, 1e-12);
}

TEST(RelativeMotion, FromPosesForwardWalkAndStop) {
  std::vector<TimedPose> poses;
  for (int k = 0; k < 5; ++k) {
    TimedPose p;
    p.t_s = k * 0.1;
    double z = k < 3 ? 0.1 * k : 0.2;  // walks 1 m/s along its optical axis, then stops
    p.world_from_cam.translation() = Eigen::Vector3d(0, 0, z);
    poses.push_back(p);
  }
  auto motions = RelativeMotionsFromPoses(poses);
  ASSERT_EQ(motions.size(), 5u);
  EXPECT_NEAR(motions[1].dt_s, 0.1, 1e-12);
  EXPECT_TRUE(motions[1].translation_valid);
  EXPECT_TRUE(motions[1].direction_in_prev.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(motions[4].stationary);
}

}  // namespace
}  // namespace egonav::geometry
