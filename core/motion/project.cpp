#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/geometry/rotation.h"
#include "core/motion/motion_pipeline.h"

namespace egonav::motion {

double GazeTolerantCosine(double angle_rad, double gaze_tolerance_rad) {
  const double a = std::abs(angle_rad);
  if (a <= gaze_tolerance_rad) return 1.0;
  const double pi = std::numbers::pi;
  return std::cos(std::min(a - gaze_tolerance_rad, pi - gaze_tolerance_rad) * pi / (pi - gaze_tolerance_rad));
}

ProjectedSignals Project(const std::vector<geometry::RelativeMotion>& motions,
                         const Eigen::Matrix3d& robot_from_cam, ForwardSignal forward_signal,
                         double cosine_min_horizontal_norm, double cosine_gaze_tolerance_deg) {
  const double tolerance_rad = cosine_gaze_tolerance_deg * std::numbers::pi / 180.0;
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
        // cos(angle) * min(1, horizontal / floor), written as the plain
        // t_x / max(horizontal, floor) without a tolerance.
        const double horizontal = std::hypot(t.x(), t.y());
        out.v[k] = tolerance_rad > 0 ? GazeTolerantCosine(std::atan2(t.y(), t.x()), tolerance_rad) *
                                           std::min(1.0, horizontal / cosine_min_horizontal_norm)
                                     : t.x() / std::max(horizontal, cosine_min_horizontal_norm);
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

namespace {

double MedianOfSorted(const std::vector<double>& x, size_t begin, size_t end) {
  return x[begin + (end - begin) / 2];
}

// Otsu's split of sorted values: the first index of the upper class that
// maximises the between-class variance.
size_t TwoClassSplit(const std::vector<double>& x) {
  const size_t n = x.size();
  double total = 0;
  for (double v : x) total += v;
  double below = 0, best = -1;
  size_t split = 0;
  for (size_t i = 1; i < n; ++i) {
    below += x[i - 1];
    const double w0 = static_cast<double>(i) / n, w1 = 1 - w0;
    const double m0 = below / i, m1 = (total - below) / (n - i);
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      split = i;
    }
  }
  return split;
}

}  // namespace

double WalkingPaceRate(const std::vector<geometry::RelativeMotion>& motions, double quantile, double min_separation) {
  std::vector<double> rates;
  for (const auto& m : motions)
    if (m.translation_valid && !m.stationary && m.parallax_rate_px_s > 0) rates.push_back(m.parallax_rate_px_s);
  if (rates.empty()) return 0;
  std::sort(rates.begin(), rates.end());
  const auto at = std::min(rates.size() - 1, static_cast<size_t>(std::clamp(quantile, 0.0, 1.0) * rates.size()));
  const double pace = rates[at];  // quantile 0.5: MedianOfSorted's element
  if (rates.size() < 4) return pace;
  std::vector<double> logs(rates.size());
  for (size_t i = 0; i < rates.size(); ++i) logs[i] = std::log(rates[i]);
  const size_t split = TwoClassSplit(logs);
  if (split == 0) return pace;
  const double slow = MedianOfSorted(rates, 0, split), fast = MedianOfSorted(rates, split, rates.size());
  return fast >= min_separation * slow ? fast : pace;
}

std::vector<double> SpeedProxyRates(const std::vector<geometry::RelativeMotion>& motions, bool ramp_into_stops) {
  const size_t n = motions.size();
  std::vector<double> out(n);
  for (size_t k = 0; k < n; ++k) out[k] = motions[k].parallax_rate_px_s;
  if (!ramp_into_stops) return out;
  for (size_t b = 0; b < n;) {
    const double rate = motions[b].parallax_rate_px_s;
    size_t e = b + 1;
    while (e < n && motions[e].parallax_rate_px_s == rate) ++e;
    // An interval followed by standing still is the walker slowing down: its
    // rate falls from twice the mean at its start to 0 at its end.
    if (rate > 0 && e < n && motions[e].stationary) {
      const double t0 = motions[b].t_s - motions[b].dt_s, t1 = motions[e - 1].t_s;
      for (size_t k = b; k < e && t1 > t0; ++k) {
        const double mid = motions[k].t_s - 0.5 * motions[k].dt_s;
        out[k] = 2 * rate * (t1 - mid) / (t1 - t0);
      }
    }
    b = e;
  }
  return out;
}

std::vector<double> ApplySpeedGate(const std::vector<double>& v,
                                   const std::vector<geometry::RelativeMotion>& motions, bool ramp_into_stops,
                                   double pace_quantile) {
  const double pace = WalkingPaceRate(motions, pace_quantile);
  if (!(pace > 0)) return v;
  const std::vector<double> rates = SpeedProxyRates(motions, ramp_into_stops);
  std::vector<double> out = v;
  for (size_t k = 0; k < out.size() && k < motions.size(); ++k)
    if (motions[k].parallax_rate_px_s > 0) out[k] *= std::min(1.0, rates[k] / pace);
  return out;
}

}  // namespace egonav::motion
