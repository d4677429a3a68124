#include <algorithm>
#include <cmath>

#include "core/geometry/rotation.h"
#include "core/motion/motion_pipeline.h"

namespace egonav::motion {

ProjectedSignals Project(const std::vector<geometry::RelativeMotion>& motions,
                         const Eigen::Matrix3d& robot_from_cam, ForwardSignal forward_signal,
                         double cosine_min_horizontal_norm) {
  const size_t n = motions.size();
  ProjectedSignals out{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0),
                       std::vector<bool>(n, false), std::vector<bool>(n, false)};
  for (size_t k = 0; k < n; ++k) {
    const geometry::RelativeMotion& m = motions[k];
    if (!(m.dt_s > 0)) continue;  // first frame: no step to measure
    if (m.rotation_valid) {
      Eigen::Matrix3d R_robot = robot_from_cam * m.prev_R_curr * robot_from_cam.transpose();
      out.w[k] = geometry::YawOf(R_robot) / m.dt_s;
      out.w_valid[k] = true;
    }
    if (m.stationary) {
      out.v[k] = 0.0;
      out.v_valid[k] = true;
    } else if (m.translation_valid && m.direction_in_prev.norm() > 0) {
      Eigen::Vector3d t = robot_from_cam * m.direction_in_prev.normalized();
      if (forward_signal == ForwardSignal::kCosine) {
        double horizontal = std::hypot(t.x(), t.y());
        out.v[k] = t.x() / std::max(horizontal, cosine_min_horizontal_norm);
      } else {
        out.v[k] = t.x() / m.dt_s;
      }
      out.v_valid[k] = true;
    }
  }
  return out;
}

std::vector<double> HoldInvalid(const std::vector<double>& x, const std::vector<bool>& valid) {
  std::vector<double> out(x.size(), 0.0);
  auto first = std::find(valid.begin(), valid.end(), true);
  if (first == valid.end()) return out;
  double held = x[static_cast<size_t>(first - valid.begin())];
  for (size_t k = 0; k < x.size(); ++k) {
    if (valid[k]) held = x[k];
    out[k] = held;
  }
  return out;
}

}  // namespace egonav::motion

namespace egonav::motion {

std::vector<double> ApplySpeedGate(const std::vector<double>& v,
                                   const std::vector<geometry::RelativeMotion>& motions) {
  std::vector<double> rates;
  for (const auto& m : motions)
    if (m.translation_valid && !m.stationary && m.parallax_rate_px_s > 0) rates.push_back(m.parallax_rate_px_s);
  if (rates.empty()) return v;
  std::nth_element(rates.begin(), rates.begin() + rates.size() / 2, rates.end());
  const double median = rates[rates.size() / 2];
  std::vector<double> out = v;
  for (size_t k = 0; k < out.size() && k < motions.size(); ++k)
    if (motions[k].parallax_rate_px_s > 0) out[k] *= std::min(1.0, motions[k].parallax_rate_px_s / median);
  return out;
}

}  // namespace egonav::motion
