// Test videos made on the fly with the ffmpeg CLI: every frame carries its
// index as an 8-bit bar code and a white marker in its top-left corner.
#pragma once

#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

namespace egonav::video::testing {

constexpr int kWidth = 160, kHeight = 120;

cv::Mat IndexedFrame(int index);           // BGR kWidth x kHeight
int DecodeIndex(const cv::Mat& image);     // inverse of IndexedFrame on an unrotated frame
cv::Point2d MarkerCentre(const cv::Mat& image);  // centroid of the bright marker

// Runs a shell command, returns its exit status.
int RunShell(const std::string& command);
// Writes `frames` indexed frames as PNGs and encodes them with libx264 at
// `fps`; `extra` is inserted before the output name (filters, flags).
void MakeVideo(const std::filesystem::path& out, int frames, double fps, const std::string& extra = "");

}  // namespace egonav::video::testing
