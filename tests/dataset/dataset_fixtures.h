// Sessions and videos with known content for the dataset tests.
#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

#include "core/dataset/session.h"

namespace egonav::dataset::testing {

// A session of `frames` frames at `fps` where every field differs from its
// default and from frame to frame, with options changed from their defaults,
// two episodes, corrections and warnings. Automatic labels: frames [0, n/3)
// forward_straight, [n/3, 2n/3) forward_left, the rest stop_straight.
Session MakeSession(int frames, double fps = 60.0);

// Test video: `frames` frames of kVideoWidth x kVideoHeight at `fps`, MJPEG in
// AVI (real encoding, decoded by OpenCV's FFmpeg backend). Frame k is uniform
// gray at level GrayLevel(k), with red bands in the outer 150 px on the left
// and right (cut off by a 4:3 centre crop, which keeps x in [160, 1120)) and
// green bands at x in [170, 200) and [1080, 1110) (kept, near the crop edges).
constexpr int kVideoWidth = 1280, kVideoHeight = 720;
inline int GrayLevel(int frame) { return 20 + 2 * frame; }
void MakeVideo(const std::filesystem::path& path, int frames, double fps = 60.0);

// Mean BGR of a small patch around (x, y).
cv::Scalar PatchMean(const cv::Mat& image, int x, int y, int half = 3);

}  // namespace egonav::dataset::testing
