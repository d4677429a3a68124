#include "core/vo/speed_chain.h"

#include <cstddef>

namespace egonav::vo {
namespace {

// One chain: its normal equations are tridiagonal (each link couples two
// neighbours), solved by the Thomas algorithm in O(n). A floor speed is a
// prior on its interval alone: x_k = log_floor_speed_k - floor_offset.
std::vector<double> SolveChain(const IntervalSpeedEvidence* in, std::size_t n, double floor_offset) {
  std::vector<double> diag(n), off(n, 0.0), rhs(n), x(n);  // off[i]: coupling of i-1 and i
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 1.0 / (in[i].log_rate_sigma * in[i].log_rate_sigma);
    diag[i] = w;
    rhs[i] = w * in[i].log_rate;
    if (in[i].has_floor_speed) {
      const double wf = 1.0 / (in[i].log_floor_speed_sigma * in[i].log_floor_speed_sigma);
      diag[i] += wf;
      rhs[i] += wf * (in[i].log_floor_speed - floor_offset);
    }
    if (i == 0) continue;
    const double ws = 1.0 / (in[i].log_step_sigma * in[i].log_step_sigma);
    diag[i] += ws;
    diag[i - 1] += ws;
    off[i] = -ws;
    rhs[i] += ws * in[i].log_step;
    rhs[i - 1] -= ws * in[i].log_step;
  }
  for (std::size_t i = 1; i < n; ++i) {
    const double m = off[i] / diag[i - 1];
    diag[i] -= m * off[i];
    rhs[i] -= m * rhs[i - 1];
  }
  x[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) x[i] = (rhs[i] - off[i + 1] * x[i + 1]) / diag[i];
  return x;
}

// Every chain solved with the floor speeds' offset fixed at `floor_offset`.
std::vector<double> FuseChains(const std::vector<IntervalSpeedEvidence>& intervals, double floor_offset) {
  std::vector<double> x;
  x.reserve(intervals.size());
  std::size_t begin = 0;
  for (std::size_t k = 1; k <= intervals.size(); ++k) {
    if (k < intervals.size() && intervals[k].linked) continue;
    const std::vector<double> chain = SolveChain(intervals.data() + begin, k - begin, floor_offset);
    x.insert(x.end(), chain.begin(), chain.end());
    begin = k;
  }
  return x;
}

}  // namespace

std::vector<double> FuseIntervalSpeeds(const std::vector<IntervalSpeedEvidence>& intervals) {
  const std::vector<double> at0 = FuseChains(intervals, 0);
  // The cost's slope in the offset c, 2 sum w (x_k(c) + c - log_floor_speed_k),
  // is affine in c (each chain's solution is), so two solves find its zero.
  const auto slope = [&](const std::vector<double>& x, double c) {
    double sum = 0;
    for (std::size_t k = 0; k < intervals.size(); ++k)
      if (const IntervalSpeedEvidence& e = intervals[k]; e.has_floor_speed)
        sum += (x[k] + c - e.log_floor_speed) / (e.log_floor_speed_sigma * e.log_floor_speed_sigma);
    return sum;
  };
  const double g0 = slope(at0, 0);
  if (g0 == 0) return at0;  // no floor speeds (or already balanced)
  const double g1 = slope(FuseChains(intervals, 1), 1);
  // g1 - g0 > 0: a chain's level follows c by less than one (its rates hold it).
  return FuseChains(intervals, -g0 / (g1 - g0));
}

}  // namespace egonav::vo
