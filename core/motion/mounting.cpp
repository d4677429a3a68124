#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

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
// The turns' axis joins the plane's normal within this angle (~10 deg).
constexpr double kMaxAxisDisagreementRad = 0.17;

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

Mounting MeanMountingOfPoses(const std::vector<geometry::TimedPose>& world_from_cam) {
  Eigen::Vector3d up_sum = Eigen::Vector3d::Zero();
  for (const geometry::TimedPose& pose : world_from_cam)
    up_sum += pose.world_from_cam.linear().transpose() * Eigen::Vector3d::UnitZ();
  return up_sum.norm() > 0 ? MountingFromUp(up_sum) : Mounting{};
}

double MountingErrorRad(const Mounting& a, const Mounting& b) {
  auto up = [](const Mounting& m) -> Eigen::Vector3d {
    return geometry::RobotFromCamera(m.pitch_down_rad, m.roll_rad).transpose() * Eigen::Vector3d::UnitZ();
  };
  return std::acos(std::clamp(up(a).dot(up(b)), -1.0, 1.0));
}

namespace {
// A run of frames whose rotations chain without a break, up to kSegmentS
// seconds: travel directions and camera orientations are compared in the
// frame of its first camera. Within a run the plane of travel is one plane,
// where each window's own first camera (its pitch and roll at that instant:
// a step's nod, a hand's sway, sampled at the gait's rhythm) would tilt each
// direction differently. Chained rotations drift (ORB VO on the synthetic
// walks tilts 1-10 deg in 30 s), so runs end after kSegmentS; the plane fit
// averages the drift within one. On a 3-minute hand-held walk, runs of 30,
// 60 and 180 s gave 1.0, 0.7 and 0.4 deg of error; runs of 5-10 s hold too
// few windows for a plane.
constexpr double kSegmentS = 60.0;

struct Segment {
  std::vector<Eigen::Vector3d> directions;  // unit travel per window, segment frame
  Eigen::Matrix3d rotation_scatter = Eigen::Matrix3d::Zero();  // of the steps' rotation vectors, segment frame
  double rotation_rad = 0;                                     // the steps' rotation angles added up
  Eigen::Matrix3d rotation_sum = Eigen::Matrix3d::Zero();      // sum over its frames of segment <- camera k
};

Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> Scatter(const std::vector<Eigen::Vector3d>& directions) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& d : directions) s += d * d.transpose();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(s);
}

bool SpansAPlane(const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>& e, size_t count) {
  // Eigen sorts the eigenvalues of a self-adjoint matrix in increasing order.
  const Eigen::Vector3d lambda = e.eigenvalues() / e.eigenvalues().sum();
  return count >= 3 && lambda(1) >= kMinPlaneSpread && lambda(0) <= kMaxNormalRatio * lambda(1);
}

// The normal of the plane the directions span, refitted once without the
// directions far from it; nullopt when they span no plane.
std::optional<Eigen::Vector3d> PlaneNormal(const std::vector<Eigen::Vector3d>& directions) {
  const auto fit = Scatter(directions);
  if (!SpansAPlane(fit, directions.size())) return std::nullopt;
  const Eigen::Vector3d normal = fit.eigenvectors().col(0);
  std::vector<Eigen::Vector3d> inliers;
  for (const Eigen::Vector3d& d : directions)
    if (std::abs(d.dot(normal)) <= kMaxPlaneResidual) inliers.push_back(d);
  if (inliers.size() == directions.size()) return normal;
  const auto refit = Scatter(inliers);
  return SpansAPlane(refit, inliers.size()) ? refit.eigenvectors().col(0) : normal;
}

// The axis the camera turned about most, where one dominates (turns and the
// gaze's wander are about the vertical; a step's nod and sway are smaller).
std::optional<Eigen::Vector3d> DominantAxis(const Eigen::Matrix3d& rotation_scatter, double rotation_rad) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(rotation_scatter);
  if (rotation_rad < kMinTotalRotationRad || e.eigenvalues()(2) < kMinAxisDominance * e.eigenvalues()(1))
    return std::nullopt;
  return e.eigenvectors().col(2);
}

// A direction of the segment frame in each of its frames' cameras, summed
// (so that segments add up weighted by length), signed as an up; zero for none.
Eigen::Vector3d SummedInCameras(const Segment& segment, const std::optional<Eigen::Vector3d>& in_segment) {
  if (!in_segment) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d up = segment.rotation_sum.transpose() * *in_segment;
  return up.y() > 0 ? -up : up;  // near -y of the optical frame (y points down)
}

double AngleRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}
}  // namespace

Mounting EstimateMounting(const std::vector<geometry::RelativeMotion>& motions, double window_s) {
  // Up, summed over the segments' frames: as the normal of the plane of
  // travel, and as the axis of the turns.
  Eigen::Vector3d up_from_travel = Eigen::Vector3d::Zero(), up_from_turns = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> all_directions;  // for the fallback on a line of travel
  Segment segment;
  Eigen::Matrix3d segment_R_prev = Eigen::Matrix3d::Identity();  // segment start <- camera k-1
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int steps = 0;
  double moving_s = 0;
  double window_start_s = motions.empty() ? 0.0 : motions.front().t_s;
  double segment_start_s = window_start_s;
  auto start_window = [&](double t_s) {
    sum.setZero();
    steps = 0;
    moving_s = 0;
    window_start_s = t_s;
  };
  auto close_window = [&](double t_s) {
    if (steps >= kMinWindowSteps && moving_s >= kMinWindowFill * window_s &&
        sum.norm() >= kMinWindowCoherence * steps)
      segment.directions.push_back(sum.normalized());
    start_window(t_s);
  };
  auto close_segment = [&](double t_s) {
    close_window(t_s);
    up_from_travel += SummedInCameras(segment, PlaneNormal(segment.directions));
    up_from_turns += SummedInCameras(segment, DominantAxis(segment.rotation_scatter, segment.rotation_rad));
    all_directions.insert(all_directions.end(), segment.directions.begin(), segment.directions.end());
    segment = {};
    segment_R_prev.setIdentity();
    segment_start_s = t_s;
  };
  Eigen::Matrix3d scatter_r = Eigen::Matrix3d::Zero();
  double total_rotation = 0;
  for (const geometry::RelativeMotion& m : motions) {
    if (m.t_s - segment_start_s >= kSegmentS) close_segment(m.t_s);
    else if (m.t_s - window_start_s >= window_s) close_window(m.t_s);
    if (!(m.dt_s > 0)) continue;
    if (!m.rotation_valid) {
      // VO measured nothing here (failed): the camera's orientation is lost,
      // and directions after it would be summed in the wrong frame (a 2 s
      // failure had tilted the estimate 14 deg). A segment starts afresh.
      close_segment(m.t_s);
      continue;
    }
    if (m.translation_valid && !m.stationary && m.direction_in_prev.norm() > 0) {
      sum += segment_R_prev * m.direction_in_prev.normalized();
      ++steps;
      moving_s += m.dt_s;
    }
    const Eigen::AngleAxisd aa(m.prev_R_curr);
    const Eigen::Vector3d omega = aa.axis() * aa.angle();
    scatter_r += omega * omega.transpose();
    total_rotation += aa.angle();
    const Eigen::Vector3d omega_in_segment = segment_R_prev * omega;
    segment.rotation_scatter += omega_in_segment * omega_in_segment.transpose();
    segment.rotation_rad += aa.angle();
    segment_R_prev = segment_R_prev * m.prev_R_curr;
    segment.rotation_sum += segment_R_prev;
  }
  close_segment(0.0);  // the last one (the time starts nothing)
  if (up_from_travel.norm() > 0) {
    // The turns' axis refines the plane where the two agree (either alone
    // was 0.8-1.4 deg off on average on the synthetic walks; see the
    // header); one far off it is some other rotation (a nod, a sway).
    if (up_from_turns.norm() > 0 && AngleRad(up_from_travel, up_from_turns) <= kMaxAxisDisagreementRad)
      return MountingFromUp(up_from_travel.normalized() + up_from_turns.normalized());
    return MountingFromUp(up_from_travel);
  }

  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rot(scatter_r);
  const bool rotation_axis_ok = total_rotation >= kMinTotalRotationRad &&
                                rot.eigenvalues()(2) >= kMinAxisDominance * rot.eigenvalues()(1);
  const Eigen::Vector3d axis = rot.eigenvectors().col(2);
  if (all_directions.size() >= 2) {
    // Travel along one line: the up is orthogonal to it; take the rotation
    // axis's component orthogonal to the travel direction.
    const Eigen::Vector3d travel = Scatter(all_directions).eigenvectors().col(2);
    if (rotation_axis_ok) {
      Eigen::Vector3d up = axis - axis.dot(travel) * travel;
      if (up.norm() > 0.5) return MountingFromUp(SignedUp(up));
    }
    return {};
  }
  if (up_from_turns.norm() > 0) return MountingFromUp(up_from_turns);
  if (rotation_axis_ok) return MountingFromUp(SignedUp(axis));
  return {};
}

}  // namespace egonav::motion
