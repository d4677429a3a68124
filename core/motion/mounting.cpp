#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/geometry/rotation.h"
#include "core/motion/motion_pipeline.h"

namespace egonav::motion {
namespace {
// A window's travel directions must add up coherently (|sum| / count) to give
// one displacement direction; below this the window is mostly standing or turning.
// (Walking with a 3 cm bob gives ~0.85.) A window must also hold translating
// steps for at least half its duration: a part-window (a start, a stop) leaves
// part of a bob cycle in its sum.
constexpr double kMinWindowCoherence = 0.7;
constexpr double kMinWindowFill = 0.5;
constexpr int kMinWindowSteps = 3;
// Windows further than this from the fitted plane (sine of the angle, ~6 deg)
// are dropped and the plane refitted once.
constexpr double kMaxPlaneResidual = 0.1;
// The travel directions span a plane when the second eigenvalue of their
// scatter is this share of the total (~ 5 deg RMS spread) and the smallest is
// well below the second.
constexpr double kMinPlaneSpread = 0.008;
constexpr double kMaxNormalRatio = 0.25;
// Rotation evidence: total rotation (rad) and dominance of the main axis.
constexpr double kMinTotalRotationRad = 0.3;
constexpr double kMinAxisDominance = 2.0;

Eigen::Vector3d SignedUp(Eigen::Vector3d up) {
  up.normalize();
  if (up.y() > 0) up = -up;  // near -y of the optical frame (y points down)
  return up;
}
}  // namespace

Mounting MountingFromUp(const Eigen::Vector3d& up_in_cam) {
  // RobotFromCamera(p, r) = Level * Rx(p) * Rz(r), so the camera-frame up is
  // Rz(-r) Rx(-p) (0, -1, 0): roll follows from x/y, |pitch| from z. The sign
  // of pitch is read back from RobotFromCamera so this stays its inverse.
  Eigen::Vector3d up = up_in_cam.normalized();
  Mounting m;
  m.roll_rad = std::atan2(-up.x(), -up.y());
  double p = std::asin(std::clamp(up.z(), -1.0, 1.0));
  auto error = [&](double pitch) {
    return (geometry::RobotFromCamera(pitch, m.roll_rad).transpose() * Eigen::Vector3d::UnitZ() - up)
        .norm();
  };
  m.pitch_down_rad = error(p) <= error(-p) ? p : -p;
  m.estimated = true;
  return m;
}

Mounting EstimateMounting(const std::vector<geometry::RelativeMotion>& motions, double window_s) {
  // Travel directions summed per window, in the window's first camera frame.
  std::vector<Eigen::Vector3d> directions;
  Eigen::Matrix3d window_R_prev = Eigen::Matrix3d::Identity();  // window start <- camera k-1
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int steps = 0;
  double moving_s = 0;
  double window_start_s = motions.empty() ? 0.0 : motions.front().t_s;
  auto start_window = [&]() {
    sum.setZero();
    steps = 0;
    moving_s = 0;
    window_R_prev.setIdentity();
  };
  auto close_window = [&]() {
    if (steps >= kMinWindowSteps && moving_s >= kMinWindowFill * window_s &&
        sum.norm() >= kMinWindowCoherence * steps)
      directions.push_back(sum.normalized());
    start_window();
  };
  Eigen::Matrix3d scatter_r = Eigen::Matrix3d::Zero();
  double total_rotation = 0;
  for (const geometry::RelativeMotion& m : motions) {
    if (m.t_s - window_start_s >= window_s) {
      close_window();
      window_start_s = m.t_s;
    }
    if (!(m.dt_s > 0)) continue;
    if (!m.rotation_valid) {
      // VO measured nothing here (failed): the window's camera frame is lost,
      // and directions after it would be summed in the wrong one (a 2 s
      // failure had tilted the estimate 14 deg). The window starts afresh.
      start_window();
      window_start_s = m.t_s;
      continue;
    }
    if (m.translation_valid && !m.stationary && m.direction_in_prev.norm() > 0) {
      sum += window_R_prev * m.direction_in_prev.normalized();
      ++steps;
      moving_s += m.dt_s;
    }
    const Eigen::AngleAxisd aa(m.prev_R_curr);
    const Eigen::Vector3d omega = aa.axis() * aa.angle();
    scatter_r += omega * omega.transpose();
    total_rotation += aa.angle();
    window_R_prev = window_R_prev * m.prev_R_curr;
  }
  close_window();

  // Eigen sorts the eigenvalues of a self-adjoint matrix in increasing order.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rot(scatter_r);
  const bool rotation_axis_ok = total_rotation >= kMinTotalRotationRad &&
                                rot.eigenvalues()(2) >= kMinAxisDominance * rot.eigenvalues()(1);
  const Eigen::Vector3d axis = rot.eigenvectors().col(2);
  if (directions.size() >= 2) {
    auto scatter = [](const std::vector<Eigen::Vector3d>& ds) {
      Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
      for (const Eigen::Vector3d& d : ds) s += d * d.transpose();
      return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(s);
    };
    auto is_plane = [](const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>& e, size_t count) {
      Eigen::Vector3d lambda = e.eigenvalues() / e.eigenvalues().sum();
      return count >= 3 && lambda(1) >= kMinPlaneSpread && lambda(0) <= kMaxNormalRatio * lambda(1);
    };
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> tr = scatter(directions);
    if (is_plane(tr, directions.size())) {
      const Eigen::Vector3d normal = tr.eigenvectors().col(0);
      std::vector<Eigen::Vector3d> inliers;
      for (const Eigen::Vector3d& d : directions)
        if (std::abs(d.dot(normal)) <= kMaxPlaneResidual) inliers.push_back(d);
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> refit = scatter(inliers);
      if (inliers.size() < directions.size() && is_plane(refit, inliers.size()))
        return MountingFromUp(SignedUp(refit.eigenvectors().col(0)));
      return MountingFromUp(SignedUp(normal));
    }
    // Travel along one line: the up is orthogonal to it; take the rotation
    // axis's component orthogonal to the travel direction.
    const Eigen::Vector3d travel = tr.eigenvectors().col(2);
    if (rotation_axis_ok) {
      Eigen::Vector3d up = axis - axis.dot(travel) * travel;
      if (up.norm() > 0.5) return MountingFromUp(SignedUp(up));
    }
    return {};
  }
  if (rotation_axis_ok) return MountingFromUp(SignedUp(axis));
  return {};
}

}  // namespace egonav::motion
