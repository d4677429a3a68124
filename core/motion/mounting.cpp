#include <algorithm>
#include <cmath>
#include <numbers>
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
// A turn axis further than this from the camera's -y (60 deg) is no vertical.
constexpr double kMaxTurnAxisTiltRad = 1.05;
// The turns' axis joins the plane's normal within this angle (10 deg);
// further off, the plane wins if it rests on this many windows whose
// directions fan out this widely (the second eigenvalue's share; the 30 s
// synthetic walks: 19-25 windows, 0.11-0.44; after each VO failure turns
// fan a new segment's directions out less: a chest walk failing every 6 s
// had 15 windows at 0.07, whose plane won at 0.05 and was 7 deg off where
// the axis was 1).
constexpr double kMaxAxisDisagreementRad = 10 * std::numbers::pi / 180;
constexpr double kMinSpreadOverAxis = 0.15;
constexpr size_t kMinWindowsOverAxis = 6;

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
// seconds. Its windows' travel directions and its steps' rotation vectors
// are taken into its first camera. Those of all segments then make one fit:
// two segments' first cameras differ by a turn about the vertical, which
// leaves the up and the plane of travel where they are, and by the pitch and
// roll of that instant. The up found is then averaged over every frame's
// camera, through its rotation from its segment's first: the mounting, the
// camera's mean orientation to gravity. (In each 1 s window's own first
// camera, a step's nod or a hand's sway sampled at the gait's rhythm had
// tilted each direction differently, and the estimate with them.) Chained
// rotations drift (ORB VO on the synthetic walks tilts 1-10 deg in 30 s), so
// segments end after kSegmentS; the fit averages the drift within one. On a
// 3-minute hand-held walk, segments of 30, 60 and 180 s gave 1.0, 0.7 and
// 0.4 deg of error.
constexpr double kSegmentS = 60.0;

// Evidence of every segment, each part in its segment's first camera.
struct Evidence {
  std::vector<Eigen::Vector3d> directions;  // unit travel per window
  Eigen::Matrix3d rotation_scatter = Eigen::Matrix3d::Zero();  // of the steps' rotation vectors
  double rotation_rad = 0;                                     // the steps' rotation angles added up
  // Sum over all frames of (segment's first camera <- camera k): an up u of
  // the segments' first cameras is, averaged over the frames' cameras,
  // orientation_sum^T u.
  Eigen::Matrix3d orientation_sum = Eigen::Matrix3d::Zero();
};

double AngleRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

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

struct Plane {
  Eigen::Vector3d normal;
  double spread = 0;  // the second eigenvalue's share of the scatter: how widely the directions fan out
  size_t windows = 0;  // the directions it was fitted to
};

// The plane the directions span, refitted once without the directions far
// from it; nullopt when they span none.
std::optional<Plane> FitPlane(const std::vector<Eigen::Vector3d>& directions) {
  const auto fit = Scatter(directions);
  if (!SpansAPlane(fit, directions.size())) return std::nullopt;
  const Eigen::Vector3d normal = fit.eigenvectors().col(0);
  const double spread = fit.eigenvalues()(1) / fit.eigenvalues().sum();
  std::vector<Eigen::Vector3d> inliers;
  for (const Eigen::Vector3d& d : directions)
    if (std::abs(d.dot(normal)) <= kMaxPlaneResidual) inliers.push_back(d);
  if (inliers.size() == directions.size()) return Plane{normal, spread, directions.size()};
  const auto refit = Scatter(inliers);
  if (!SpansAPlane(refit, inliers.size())) return Plane{normal, spread, directions.size()};
  return Plane{refit.eigenvectors().col(0), refit.eigenvalues()(1) / refit.eigenvalues().sum(), inliers.size()};
}

// The axis the camera turned about most, where one dominates (turns and the
// gaze's wander are about the vertical; a step's nod and sway are smaller)
// and it could be the vertical: within kMaxTurnAxisTiltRad of the camera's
// -y. (A straight walk whose only rotation is the nod has the camera's x for
// its axis: taken for the up, it had given a roll of 84 deg.)
std::optional<Eigen::Vector3d> DominantAxis(const Evidence& evidence) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(evidence.rotation_scatter);
  if (evidence.rotation_rad < kMinTotalRotationRad || e.eigenvalues()(2) < kMinAxisDominance * e.eigenvalues()(1))
    return std::nullopt;
  const Eigen::Vector3d axis = SignedUp(e.eigenvectors().col(2));
  if (AngleRad(axis, -Eigen::Vector3d::UnitY()) > kMaxTurnAxisTiltRad) return std::nullopt;
  return axis;
}

// An up of the segments' first cameras, averaged over the frames' cameras.
Eigen::Vector3d InCameras(const Evidence& evidence, const Eigen::Vector3d& up_in_segments) {
  return SignedUp(evidence.orientation_sum.transpose() * up_in_segments);
}

}  // namespace

Mounting EstimateMounting(const std::vector<geometry::RelativeMotion>& motions, double window_s) {
  Evidence evidence;
  Eigen::Matrix3d segment_R_prev = Eigen::Matrix3d::Identity();  // segment's first camera <- camera k-1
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
      evidence.directions.push_back(sum.normalized());
    start_window(t_s);
  };
  auto start_segment = [&](double t_s) {
    close_window(t_s);
    segment_R_prev.setIdentity();
    segment_start_s = t_s;
  };
  for (const geometry::RelativeMotion& m : motions) {
    if (m.t_s - segment_start_s >= kSegmentS) start_segment(m.t_s);
    else if (m.t_s - window_start_s >= window_s) close_window(m.t_s);
    if (!(m.dt_s > 0)) continue;
    if (!m.rotation_valid) {
      // VO measured nothing here (failed): the camera's orientation is lost,
      // and directions after it would be summed in the wrong frame (a 2 s
      // failure had tilted the estimate 14 deg). A segment starts afresh.
      start_segment(m.t_s);
      continue;
    }
    if (m.translation_valid && !m.stationary && m.direction_in_prev.norm() > 0) {
      sum += segment_R_prev * m.direction_in_prev.normalized();
      ++steps;
      moving_s += m.dt_s;
    }
    const Eigen::AngleAxisd aa(m.prev_R_curr);
    const Eigen::Vector3d omega_in_segment = segment_R_prev * (aa.axis() * aa.angle());
    evidence.rotation_scatter += omega_in_segment * omega_in_segment.transpose();
    evidence.rotation_rad += aa.angle();
    segment_R_prev = segment_R_prev * m.prev_R_curr;
    evidence.orientation_sum += segment_R_prev;
  }
  close_window(0.0);  // the last one (the time starts nothing)

  const std::optional<Eigen::Vector3d> axis = DominantAxis(evidence);
  if (const std::optional<Plane> plane = FitPlane(evidence.directions)) {
    // The turns' axis refines the plane where the two agree. Where they do
    // not, the axis is some other rotation (a nod, a sway), unless the plane
    // rests on little: few windows, or directions that hardly fan out (a
    // chest camera's first 10 s: 5 windows, 43 deg from a clear turn axis
    // and 28 deg off the truth; the pipeline test's 6 s walk: 3 windows,
    // 10 deg off).
    const Eigen::Vector3d up = SignedUp(plane->normal);
    if (!axis) return MountingFromUp(InCameras(evidence, up));
    const Eigen::Vector3d turn_up = SignedUp(*axis);
    if (AngleRad(up, turn_up) <= kMaxAxisDisagreementRad) return MountingFromUp(InCameras(evidence, up + turn_up));
    const bool plane_holds = plane->spread >= kMinSpreadOverAxis && plane->windows >= kMinWindowsOverAxis;
    return MountingFromUp(InCameras(evidence, plane_holds ? up : turn_up));
  }
  if (evidence.directions.size() >= 2) {
    // Travel along one line: the up is orthogonal to it; take the rotation
    // axis's component orthogonal to the travel direction.
    const Eigen::Vector3d travel = Scatter(evidence.directions).eigenvectors().col(2);
    if (axis) {
      const Eigen::Vector3d up = *axis - axis->dot(travel) * travel;
      if (up.norm() > 0.5) return MountingFromUp(InCameras(evidence, up));
    }
    return {};
  }
  if (axis) return MountingFromUp(InCameras(evidence, *axis));
  return {};
}

}  // namespace egonav::motion
