// The floor under a walking camera, found in one keyframe interval's
// triangulated points: the camera's height above it, in the interval's
// baseline, is the interval's baseline in camera heights. A phone is carried
// at a steady height, so this is a speed proxy that does not depend on what
// the camera looks at (the parallax rate is speed over the scene's range: a
// far wall looks slow), and it holds across a turn on the spot, where the
// scale chain (speed_chain.h) loses its shared points.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace egonav::vo {

struct FloorOptions {
  // The floor's normal is searched over the camera's pitch (looking down,
  // degrees) and roll (either side) in steps of `step_deg`.
  double max_pitch_down_deg = 45;
  double max_roll_deg = 15;
  double step_deg = 1;
  double band = 0.04;   // a floor point lies within this fraction of the height of the plane
  int min_points = 20;  // points on the floor that make a fit
};

struct FloorFit {
  bool valid = false;  // at least min_points on the plane
  double height = 0;   // camera centre to the floor, in the points' unit (> 0 when valid)
  int points = 0;      // points within the band
  Eigen::Vector3d up = Eigen::Vector3d::Zero();  // the floor's normal in the camera frame (towards the camera)
};

// `points`: 3-D points in the camera's optical frame (x right, y down, z
// forward). The floor is the plane below the camera, within the searched
// pitch and roll, that the most points lie on (a point counts for the plane
// when its height under the camera is within `band` of the plane's).
FloorFit FitFloor(const std::vector<Eigen::Vector3d>& points, const FloorOptions& options);

}  // namespace egonav::vo
