#include "core/geometry/rotation.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

namespace egonav::geometry {

Eigen::Matrix3d RobotFromOpticalLevel() {
  Eigen::Matrix3d R;
  R << 0, 0, 1,   //
      -1, 0, 0,   //
      0, -1, 0;
  return R;
}

Eigen::Matrix3d RobotFromCamera(double pitch_down_rad, double roll_rad) {
  // In the level optical frame (y down), looking down turns +z (forward)
  // towards +y, a negative rotation about +x (right); roll is about the
  // optical axis, positive turning +x (right) towards +y (down).
  Eigen::Matrix3d level_from_cam =
      (Eigen::AngleAxisd(-pitch_down_rad, Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  return RobotFromOpticalLevel() * level_from_cam;
}

double YawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

double RotationAngle(const Eigen::Matrix3d& R) {
  double c = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  double na = a.norm(), nb = b.norm();
  if (na == 0 || nb == 0) return 0.0;
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Eigen::Matrix3d ProjectToRotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) {
    Eigen::Matrix3d U = svd.matrixU();
    U.col(2) *= -1;
    R = U * svd.matrixV().transpose();
  }
  return R;
}

}  // namespace egonav::geometry
