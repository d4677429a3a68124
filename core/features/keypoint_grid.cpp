#include "core/features/keypoint_grid.h"

#include <algorithm>
#include <cmath>

namespace egonav::features {

std::vector<cv::KeyPoint> SpreadOverGrid(std::vector<cv::KeyPoint> keypoints, cv::Size image_size,
                                         int max_keypoints, int cells_across) {
  if (max_keypoints < 0 || static_cast<int>(keypoints.size()) <= max_keypoints) return keypoints;
  std::sort(keypoints.begin(), keypoints.end(),
            [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  double cell = std::max(1.0, static_cast<double>(image_size.width) / cells_across);
  int cols = std::max(1, static_cast<int>(std::ceil(image_size.width / cell)));
  int rows = std::max(1, static_cast<int>(std::ceil(image_size.height / cell)));
  int per_cell = std::max(1, max_keypoints / (cols * rows));
  std::vector<int> used(static_cast<size_t>(cols * rows), 0);
  std::vector<cv::KeyPoint> kept, rest;
  kept.reserve(static_cast<size_t>(max_keypoints));
  for (const cv::KeyPoint& kp : keypoints) {
    int cx = std::clamp(static_cast<int>(kp.pt.x / cell), 0, cols - 1);
    int cy = std::clamp(static_cast<int>(kp.pt.y / cell), 0, rows - 1);
    int& n = used[static_cast<size_t>(cy * cols + cx)];
    if (n < per_cell) {
      ++n;
      kept.push_back(kp);
    } else {
      rest.push_back(kp);
    }
  }
  for (size_t i = 0; i < rest.size() && static_cast<int>(kept.size()) < max_keypoints; ++i) kept.push_back(rest[i]);
  if (static_cast<int>(kept.size()) > max_keypoints) kept.resize(static_cast<size_t>(max_keypoints));
  std::sort(kept.begin(), kept.end(),
            [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  return kept;
}

}  // namespace egonav::features
