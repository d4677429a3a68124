// Shared helpers of the learned-feature tests: golden arrays as OpenCV/STL values.
#pragma once

#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>

#include "core/util/npy.h"

namespace egonav::features::testing_util {

inline cv::Mat ReadU8Image(const std::filesystem::path& path) {
  NpyArray a = ReadNpy(path);
  std::vector<uint8_t> v = a.Values<uint8_t>();
  return cv::Mat(static_cast<int>(a.shape[0]), static_cast<int>(a.shape[1]), CV_8UC1, v.data()).clone();
}

inline cv::Mat ReadF32Matrix(const std::filesystem::path& path) {
  NpyArray a = ReadNpy(path);
  std::vector<float> v = a.Values<float>();
  const int rows = static_cast<int>(a.shape[0]);
  const int cols = a.shape.size() > 1 ? static_cast<int>(a.NumElements() / a.shape[0]) : 1;
  return cv::Mat(rows, cols, CV_32F, v.data()).clone();
}

inline double MaxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return 1e30;
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, static_cast<double>(std::abs(a[i] - b[i])));
  return m;
}

}  // namespace egonav::features::testing_util
