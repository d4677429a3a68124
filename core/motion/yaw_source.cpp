#include "core/motion/yaw_source.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <numbers>

#include "core/geometry/rotation.h"
#include "core/util/error.h"

namespace egonav::motion {

std::vector<Eigen::Matrix3d> ChainRotations(const std::vector<geometry::RelativeMotion>& motions) {
  std::vector<Eigen::Matrix3d> out(motions.size(), Eigen::Matrix3d::Identity());
  for (size_t k = 1; k < motions.size(); ++k) {
    out[k] = out[k - 1];
    if (motions[k].rotation_valid && motions[k].dt_s > 0) out[k] = out[k - 1] * motions[k].prev_R_curr;
  }
  return out;
}

TravelHeadings TravelHeadingsOf(const std::vector<geometry::RelativeMotion>& motions,
                                const std::vector<Eigen::Matrix3d>& world_R_cam,
                                const Eigen::Matrix3d& robot_from_cam, double min_horizontal_norm) {
  if (world_R_cam.size() != motions.size())
    throw Error("yaw source", "", "world_R_cam has " + std::to_string(world_R_cam.size()) +
                                      " rotations for " + std::to_string(motions.size()) + " motions");
  const size_t n = motions.size();
  TravelHeadings out{std::vector<double>(n, 0.0), std::vector<bool>(n, false)};
  bool any = false;
  double last = 0;
  for (size_t k = 1; k < n; ++k) {
    const geometry::RelativeMotion& m = motions[k];
    if (!(m.dt_s > 0) || m.stationary || !m.translation_valid || m.direction_in_prev.norm() == 0) continue;
    Eigen::Vector3d d = robot_from_cam * world_R_cam[k - 1] * m.direction_in_prev.normalized();
    if (std::hypot(d.x(), d.y()) < min_horizontal_norm) continue;
    double h = std::atan2(d.y(), d.x());
    if (any) h = last + std::remainder(h - last, 2 * std::numbers::pi);
    out.heading_rad[k] = last = h;
    out.valid[k] = any = true;
  }
  return out;
}

std::vector<double> CameraHeadings(const std::vector<geometry::RelativeMotion>& motions,
                                   const Eigen::Matrix3d& robot_from_cam) {
  std::vector<double> out(motions.size(), 0.0);
  double sum = 0;
  for (size_t k = 0; k < motions.size(); ++k) {
    const geometry::RelativeMotion& m = motions[k];
    if (k > 0 && m.rotation_valid && m.dt_s > 0)
      sum += geometry::YawOf(robot_from_cam * m.prev_R_curr * robot_from_cam.transpose());
    out[k] = sum;
  }
  return out;
}

std::vector<double> WindowedRate(const std::vector<double>& t_s, const std::vector<double>& angle,
                                 const std::vector<bool>& valid, double window_s, int end_samples,
                                 std::vector<bool>* rate_valid) {
  if (t_s.size() != angle.size() || t_s.size() != valid.size())
    throw Error("windowed rate", "", "times, angles and flags must have the same length");
  if (!(window_s > 0) || !std::isfinite(window_s))
    throw Error("windowed rate", "", "window must be > 0 s, got " + std::to_string(window_s));
  if (end_samples < 1) throw Error("windowed rate", "", "end_samples must be >= 1");
  const size_t n = t_s.size();
  std::vector<double> tv, av;  // valid samples
  for (size_t k = 0; k < n; ++k)
    if (valid[k]) {
      tv.push_back(t_s[k]);
      av.push_back(angle[k]);
    }
  std::vector<double> rate(n, 0.0);
  std::vector<bool> ok(n, false);
  const double half = 0.5 * window_s, eps = 1e-9;
  for (size_t k = 0; k < n; ++k) {
    size_t lo = static_cast<size_t>(std::lower_bound(tv.begin(), tv.end(), t_s[k] - half - eps) - tv.begin());
    size_t hi = static_cast<size_t>(std::upper_bound(tv.begin(), tv.end(), t_s[k] + half + eps) - tv.begin());
    if (hi < lo + 2) continue;
    const size_t m = std::min<size_t>(static_cast<size_t>(end_samples), (hi - lo) / 2);
    double ta = 0, aa = 0, tb = 0, ab = 0;
    for (size_t i = 0; i < m; ++i) {
      ta += tv[lo + i];
      aa += av[lo + i];
      tb += tv[hi - 1 - i];
      ab += av[hi - 1 - i];
    }
    if (tv[hi - 1] - tv[lo] < half) continue;
    rate[k] = (ab - aa) / (tb - ta);
    ok[k] = true;
  }
  if (rate_valid) *rate_valid = ok;
  return rate;
}

namespace {

// Circular mean gaze offset (camera heading - body heading, in (-pi, pi])
// over the valid path samples of the travel run that ends (step -1) or starts
// (step +1) at frame `from`, within end_window_s of it; nullopt without one.
std::optional<double> GazeOffsetNextTo(const std::vector<double>& t_s, const std::vector<double>& camera_heading,
                                       const TravelHeadings& path, const std::vector<int>& travel_sign, size_t from,
                                       int step, double end_window_s) {
  const int sign = travel_sign[from];
  double sum_cos = 0, sum_sin = 0;
  int count = 0;
  for (long k = static_cast<long>(from); k >= 1 && k < static_cast<long>(t_s.size()); k += step) {
    const size_t i = static_cast<size_t>(k);
    if (travel_sign[i] != sign || std::abs(t_s[i] - t_s[from]) > end_window_s) break;
    if (!path.valid[i]) continue;
    const double body = path.heading_rad[i] + (sign < 0 ? std::numbers::pi : 0.0);
    sum_cos += std::cos(camera_heading[i - 1] - body);
    sum_sin += std::sin(camera_heading[i - 1] - body);
    ++count;
  }
  if (count == 0) return std::nullopt;
  return std::atan2(sum_sin, sum_cos);
}

}  // namespace

std::vector<StopTurn> StopTurns(const std::vector<double>& t_s, const std::vector<double>& camera_heading,
                                const TravelHeadings& path, const std::vector<int>& travel_sign,
                                double end_window_s) {
  const size_t n = t_s.size();
  if (camera_heading.size() != n || path.heading_rad.size() != n || path.valid.size() != n ||
      travel_sign.size() != n)
    throw Error("yaw source", "", "signals to find stops in must have the same length");
  std::vector<StopTurn> stops;
  for (size_t a = 0; a < n;) {
    if (travel_sign[a] != 0) {
      ++a;
      continue;
    }
    size_t e = a;
    while (e < n && travel_sign[e] == 0) ++e;
    if (a > 0 && e < n) {
      StopTurn stop{a, e, 0, 0, false};
      const auto [lo, hi] = std::minmax_element(camera_heading.begin() + static_cast<long>(a - 1),
                                                camera_heading.begin() + static_cast<long>(e + 1));
      stop.camera_sweep_rad = *hi - *lo;
      const auto before = GazeOffsetNextTo(t_s, camera_heading, path, travel_sign, a - 1, -1, end_window_s);
      const auto after = GazeOffsetNextTo(t_s, camera_heading, path, travel_sign, e, +1, end_window_s);
      if (before && after) {
        stop.body_turn_rad = camera_heading[e] - camera_heading[a - 1] - (*after - *before);
        stop.measured = true;
      }
      stops.push_back(stop);
    }
    a = e;
  }
  return stops;
}

double MedianGazeOffPathDeg(const std::vector<geometry::RelativeMotion>& motions,
                            const std::vector<double>& camera_heading, const TravelHeadings& path,
                            double walking_pace_rate, size_t min_steps) {
  const size_t n = motions.size();
  if (camera_heading.size() != n || path.heading_rad.size() != n || path.valid.size() != n)
    throw Error("yaw source", "", "motions, camera headings and travel headings must have the same length");
  std::vector<double> off_deg;
  for (size_t k = 1; k < n; ++k) {
    if (!path.valid[k] || !(motions[k].parallax_rate_px_s >= 0.5 * walking_pace_rate)) continue;
    double off = std::abs(std::remainder(camera_heading[k - 1] - path.heading_rad[k], 2 * std::numbers::pi));
    off = std::min(off, std::numbers::pi - off);
    off_deg.push_back(off * 180 / std::numbers::pi);
  }
  if (off_deg.size() < std::max<size_t>(min_steps, 1)) return std::numeric_limits<double>::quiet_NaN();
  auto mid = off_deg.begin() + static_cast<long>(off_deg.size() / 2);
  std::nth_element(off_deg.begin(), mid, off_deg.end());
  return *mid;
}

std::vector<double> ComposeYawRate(const std::vector<bool>& translating, const std::vector<double>& path_rate,
                                   const std::vector<bool>& path_valid, const std::vector<double>& in_place_rate) {
  const size_t n = translating.size();
  if (path_rate.size() != n || path_valid.size() != n || in_place_rate.size() != n)
    throw Error("yaw source", "", "signals to compose must have the same length");
  std::vector<double> out(n);
  for (size_t k = 0; k < n; ++k) out[k] = translating[k] && path_valid[k] ? path_rate[k] : in_place_rate[k];
  return out;
}

}  // namespace egonav::motion
