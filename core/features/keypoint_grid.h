// Spreading keypoints over the image: VO needs matches everywhere, not just on
// the most textured object, or the rotation and epipolar fits are badly
// conditioned.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace egonav::features {

// Keeps at most `max_keypoints` of `keypoints`, the strongest (by response)
// of each cell of a grid of about square cells (`cells_across` columns), then
// fills up with the strongest of the rest. Order of the result: by response.
std::vector<cv::KeyPoint> SpreadOverGrid(std::vector<cv::KeyPoint> keypoints, cv::Size image_size,
                                         int max_keypoints, int cells_across = 8);

}  // namespace egonav::features
