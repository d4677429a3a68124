// Small rotation helpers on Eigen types.
//
// Frames: the camera optical frame is x right, y down, z forward (OpenCV). The
// robot frame is x forward, y left, z up (REP 103). Transforms are named
// `a_from_b`: p_a = a_from_b * p_b.
#pragma once

#include <Eigen/Geometry>

namespace egonav::geometry {

// Rotation taking camera-optical coordinates to robot-frame coordinates for a
// camera that looks straight ahead, level (x_robot = z_cam, y_robot = -x_cam,
// z_robot = -y_cam).
Eigen::Matrix3d RobotFromOpticalLevel();

// robot_from_cam for a camera mounted with `pitch_down_rad` (positive = looking
// down at the floor) and `roll_rad` (positive = clockwise as seen from behind,
// i.e. right side down), applied in that order on top of RobotFromOpticalLevel.
Eigen::Matrix3d RobotFromCamera(double pitch_down_rad, double roll_rad);

// Yaw of a rotation about the robot z axis: atan2(R(1,0), R(0,0)) with 0-based
// indices (SPEC §3 writes it 1-based).
double YawOf(const Eigen::Matrix3d& R);

// Angle of a rotation matrix in radians, in [0, pi].
double RotationAngle(const Eigen::Matrix3d& R);

// Angle between two vectors in radians, in [0, pi]; 0 if either is zero.
double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// Nearest rotation matrix to M (SVD projection onto SO(3)).
Eigen::Matrix3d ProjectToRotation(const Eigen::Matrix3d& M);

}  // namespace egonav::geometry
