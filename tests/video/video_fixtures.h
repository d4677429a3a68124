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
// Encodes `frames` of FFmpeg's moving testsrc2 pattern (`width` x `height`)
// with libx264 (B-frames on) at `fps`; `extra` goes before the output name
// (e.g. "-g 250", a setpts filter for variable frame rate, "-c:v libx265",
// which overrides the codec).
void MakeTestsrcVideo(const std::filesystem::path& out, int frames, double fps, int width, int height,
                      const std::string& extra = "");

}  // namespace egonav::video::testing
