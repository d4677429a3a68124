#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/features/classical.h"
#include "core/util/error.h"

namespace egonav::features {
namespace {

// Rows of the distance matrix computed at once: bounds memory to
// kBlockRows x n1 floats however many keypoints there are.
constexpr int kBlockRows = 512;

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Hamming distances of 8-byte-multiple descriptors. cv::batchDistance calls a
// norm function per pair, which costs more than the popcounts; the popcnt
// instruction is not in the x86-64 baseline, hence the runtime dispatch.
template <bool kPopcnt>
void HammingRows(const cv::Mat& d0, const cv::Mat& d1, int begin, int end, RowMatrix* out) {
  const int words = d0.cols / 8;
  for (int r = begin; r < end; ++r) {
    const auto* a = reinterpret_cast<const uint64_t*>(d0.ptr(r));
    float* row = out->data() + static_cast<ptrdiff_t>(r - begin) * d1.rows;
    for (int j = 0; j < d1.rows; ++j) {
      const auto* b = reinterpret_cast<const uint64_t*>(d1.ptr(j));
      int d = 0;
      for (int w = 0; w < words; ++w) d += __builtin_popcountll(a[w] ^ b[w]);
      row[j] = static_cast<float>(d);
    }
  }
}
#if defined(__x86_64__)
__attribute__((target("popcnt"))) void HammingRowsPopcnt(const cv::Mat& d0, const cv::Mat& d1, int begin, int end,
                                                         RowMatrix* out) {
  HammingRows<true>(d0, d1, begin, end, out);
}
#endif

// Squared L2 (float) or Hamming (binary) distances of rows [begin, end) of d0 to all rows of d1.
RowMatrix DistanceBlock(const cv::Mat& d0, const cv::Mat& d1, DescriptorType type, int begin, int end,
                        const Eigen::VectorXf& norms1) {
  if (type == DescriptorType::kBinary && d0.cols % 8 == 0) {
    RowMatrix out(end - begin, d1.rows);
#if defined(__x86_64__)
    if (__builtin_cpu_supports("popcnt")) {
      HammingRowsPopcnt(d0, d1, begin, end, &out);
      return out;
    }
#endif
    HammingRows<false>(d0, d1, begin, end, &out);
    return out;
  }
  if (type == DescriptorType::kBinary) {
    cv::Mat dist;
    cv::batchDistance(d0.rowRange(begin, end), d1, dist, CV_32S, cv::noArray(), cv::NORM_HAMMING);
    RowMatrix out(end - begin, d1.rows);
    cv::Mat view(out.rows(), out.cols(), CV_32F, out.data());
    dist.convertTo(view, CV_32F);
    return out;
  }
  Eigen::Map<const RowMatrix> a(d0.ptr<float>(begin), end - begin, d0.cols);
  Eigen::Map<const RowMatrix> b(d1.ptr<float>(), d1.rows, d1.cols);
  RowMatrix g = -2.f * (a * b.transpose());
  Eigen::VectorXf norms0 = a.rowwise().squaredNorm();
  g.colwise() += norms0;
  g.rowwise() += norms1.transpose();
  return g.cwiseMax(0.f);
}

}  // namespace

MnnMatcher::MnnMatcher(const MatcherOptions& options) : options_(options) { options_.Check(); }

std::vector<Match> MnnMatcher::MatchFeatures(const Features& f0, const Features& f1) {
  if (f0.size() == 0 || f1.size() == 0 || f0.descriptors.empty() || f1.descriptors.empty()) return {};
  if (f0.type != f1.type || f0.descriptors.cols != f1.descriptors.cols ||
      f0.descriptors.type() != f1.descriptors.type())
    throw Error("matcher", "mnn", "descriptors of the two images have different types or lengths");
  const DescriptorType type = f0.type;
  cv::Mat d0 = f0.descriptors.isContinuous() ? f0.descriptors : f0.descriptors.clone();
  cv::Mat d1 = f1.descriptors.isContinuous() ? f1.descriptors : f1.descriptors.clone();
  const int n0 = d0.rows, n1 = d1.rows;
  const float inf = std::numeric_limits<float>::infinity();

  Eigen::VectorXf norms1;
  if (type == DescriptorType::kFloat)
    norms1 = Eigen::Map<const RowMatrix>(d1.ptr<float>(), n1, d1.cols).rowwise().squaredNorm();

  std::vector<int> best(n0, -1);
  std::vector<float> best_d(n0, inf), second_d(n0, inf);
  std::vector<int> col_best(n1, -1);
  std::vector<float> col_best_d(n1, inf);
  for (int begin = 0; begin < n0; begin += kBlockRows) {
    int end = std::min(n0, begin + kBlockRows);
    RowMatrix dist = DistanceBlock(d0, d1, type, begin, end, norms1);
    for (int r = 0; r < dist.rows(); ++r) {
      int i = begin + r;
      for (int j = 0; j < n1; ++j) {
        float d = dist(r, j);
        if (d < best_d[i]) {
          second_d[i] = best_d[i];
          best_d[i] = d;
          best[i] = j;
        } else if (d < second_d[i]) {
          second_d[i] = d;
        }
        if (d < col_best_d[j]) {
          col_best_d[j] = d;
          col_best[j] = i;
        }
      }
    }
  }

  std::vector<Match> matches;
  for (int i = 0; i < n0; ++i) {
    int j = best[i];
    if (j < 0) continue;
    if (options_.mutual && col_best[j] != i) continue;
    // Distances as Lowe compares them: L2 (not squared) and Hamming.
    float d1 = type == DescriptorType::kFloat ? std::sqrt(best_d[i]) : best_d[i];
    float d2 = type == DescriptorType::kFloat ? std::sqrt(second_d[i]) : second_d[i];
    if (options_.ratio < 1.f && !(d1 < options_.ratio * d2)) continue;
    float score = std::isinf(d2) ? 1.f : (d2 > 0 ? std::clamp(1.f - d1 / d2, 0.f, 1.f) : 0.f);
    matches.push_back({i, j, score});
  }
  return matches;
}

}  // namespace egonav::features
