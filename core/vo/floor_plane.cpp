#include "core/vo/floor_plane.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace egonav::vo {

FloorFit FitFloor(const std::vector<Eigen::Vector3d>& points, const FloorOptions& options) {
  constexpr double kDeg = std::numbers::pi / 180;
  FloorFit best;
  std::vector<double> heights;
  heights.reserve(points.size());
  const int pitch_steps = static_cast<int>(std::floor(options.max_pitch_down_deg / options.step_deg + 1e-9));
  const int roll_steps = static_cast<int>(std::floor(options.max_roll_deg / options.step_deg + 1e-9));
  for (int p = 0; p <= pitch_steps; ++p)
    for (int r = -roll_steps; r <= roll_steps; ++r) {
      const double pitch = p * options.step_deg * kDeg, roll = r * options.step_deg * kDeg;
      // Up in the camera frame: -y for a level camera, leaning towards -z as it looks down.
      const Eigen::Vector3d up(std::sin(roll) * std::cos(pitch), -std::cos(roll) * std::cos(pitch), -std::sin(pitch));
      heights.clear();
      for (const Eigen::Vector3d& x : points)
        if (const double h = -up.dot(x); h > 0) heights.push_back(h);
      std::sort(heights.begin(), heights.end());
      // The densest band [h, h * (1 + band)) over the sorted heights.
      for (size_t i = 0, j = 0; i < heights.size(); ++i) {
        while (j < heights.size() && heights[j] < heights[i] * (1 + options.band)) ++j;
        const int count = static_cast<int>(j - i);
        if (count > best.points) {
          best.points = count;
          best.height = heights[i + (j - i) / 2];
          best.up = up;
        }
      }
    }
  best.valid = best.points >= options.min_points;
  return best;
}

}  // namespace egonav::vo
