#include <algorithm>
#include <vector>

#include "core/motion/motion_pipeline.h"
#include "core/util/error.h"

namespace egonav::motion {

std::vector<double> Clip(const std::vector<double>& x, double lo, double hi) {
  std::vector<double> out(x.size());
  for (size_t k = 0; k < x.size(); ++k) out[k] = std::clamp(x[k], lo, hi);
  return out;
}

std::vector<double> MedianFilter(const std::vector<double>& x, int window, bool centered) {
  if (window < 1 || window % 2 == 0)
    throw Error("median filter", "", "window must be odd and >= 1, got " + std::to_string(window));
  const long n = static_cast<long>(x.size());
  const long half = window / 2;
  std::vector<double> out(x.size()), buf;
  buf.reserve(static_cast<size_t>(window));
  for (long k = 0; k < n; ++k) {
    long lo = centered ? k - half : k - window + 1;
    long hi = centered ? k + half : k;
    lo = std::max(lo, 0L);
    hi = std::min(hi, n - 1);
    buf.assign(x.begin() + lo, x.begin() + hi + 1);
    size_t mid = buf.size() / 2;
    std::nth_element(buf.begin(), buf.begin() + static_cast<long>(mid), buf.end());
    double m = buf[mid];
    if (buf.size() % 2 == 0) {  // truncated window of even size: mean of the two middle values
      double lower = *std::max_element(buf.begin(), buf.begin() + static_cast<long>(mid));
      m = 0.5 * (m + lower);
    }
    out[static_cast<size_t>(k)] = m;
  }
  return out;
}

namespace {
void CheckNoise(double q, double r) {
  if (!(q > 0) || !(r > 0)) throw Error("kalman filter", "", "q and r must be > 0");
}

struct ForwardPass {
  std::vector<double> x, p, p_pred;  // filtered mean/variance, predicted variance
};

ForwardPass Filter(const std::vector<double>& z, double q, double r, const std::vector<bool>& measured) {
  if (!measured.empty() && measured.size() != z.size())
    throw Error("kalman filter", "", "the measured flags must be as many as the samples");
  ForwardPass f{std::vector<double>(z.size()), std::vector<double>(z.size()),
                std::vector<double>(z.size())};
  double x = 0, p = 0;
  for (size_t k = 0; k < z.size(); ++k) {
    if (k == 0) {
      x = z[0];
      p = r;
      f.p_pred[0] = r;
    } else {
      double pp = p + q;  // predict: random walk
      if (measured.empty() || measured[k]) {
        double gain = pp / (pp + r);
        x += gain * (z[k] - x);
        p = (1 - gain) * pp;
      } else {
        p = pp;
      }
      f.p_pred[k] = pp;
    }
    f.x[k] = x;
    f.p[k] = p;
  }
  return f;
}
}  // namespace

std::vector<double> KalmanFilter(const std::vector<double>& z, double q, double r, const std::vector<bool>& measured) {
  CheckNoise(q, r);
  return Filter(z, q, r, measured).x;
}

std::vector<double> RtsSmoother(const std::vector<double>& z, double q, double r, const std::vector<bool>& measured) {
  CheckNoise(q, r);
  ForwardPass f = Filter(z, q, r, measured);
  std::vector<double> xs = f.x;
  for (size_t k = z.size(); k-- > 1;) {
    // x_{k-1|N} = x_{k-1|k-1} + C (x_{k|N} - x_{k|k-1}), C = P_{k-1|k-1} / P_{k|k-1};
    // the random walk predicts x_{k|k-1} = x_{k-1|k-1}.
    double c = f.p[k - 1] / f.p_pred[k];
    xs[k - 1] = f.x[k - 1] + c * (xs[k] - f.x[k - 1]);
  }
  return xs;
}

}  // namespace egonav::motion
