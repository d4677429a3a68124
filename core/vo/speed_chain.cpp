#include "core/vo/speed_chain.h"

#include <cstddef>

namespace egonav::vo {
namespace {

// One chain: its normal equations are tridiagonal (each link couples two
// neighbours), solved by the Thomas algorithm in O(n).
std::vector<double> SolveChain(const IntervalSpeedEvidence* in, std::size_t n) {
  std::vector<double> diag(n), off(n, 0.0), rhs(n), x(n);  // off[i]: coupling of i-1 and i
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 1.0 / (in[i].log_rate_sigma * in[i].log_rate_sigma);
    diag[i] = w;
    rhs[i] = w * in[i].log_rate;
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

}  // namespace

std::vector<double> FuseIntervalSpeeds(const std::vector<IntervalSpeedEvidence>& intervals) {
  std::vector<double> x;
  x.reserve(intervals.size());
  std::size_t begin = 0;
  for (std::size_t k = 1; k <= intervals.size(); ++k) {
    if (k < intervals.size() && intervals[k].linked) continue;
    const std::vector<double> chain = SolveChain(intervals.data() + begin, k - begin);
    x.insert(x.end(), chain.begin(), chain.end());
    begin = k;
  }
  return x;
}

}  // namespace egonav::vo
