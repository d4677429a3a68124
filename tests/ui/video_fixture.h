// A small real video written with OpenCV (MJPG in AVI): frame k is a flat
// colour whose blue channel encodes k, so tests can tell frames apart.
#pragma once

#include <filesystem>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace egonav::ui::testing {

inline cv::Scalar FrameColour(int k) { return cv::Scalar(4 * (k % 60), 40, 200); }  // BGR

inline void WriteTestVideo(const std::filesystem::path& path, int frames, int w = 320, int h = 180, double fps = 60) {
  cv::VideoWriter out(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, cv::Size(w, h));
  for (int k = 0; k < frames; ++k) {
    cv::Mat img(h, w, CV_8UC3, FrameColour(k));
    // Texture so feature detectors find corners.
    for (int i = 0; i < 40; ++i)
      cv::rectangle(img, cv::Rect((i * 37 + k) % (w - 12), 24 + (i * 53) % (h - 36), 10, 10), cv::Scalar(255, 255, 255), -1);
    out.write(img);
  }
}

// Mean blue of the untextured top-left corner -> frame index (mod 60).
inline int DecodeFrameIndex(const cv::Mat& img) {
  cv::Scalar m = cv::mean(img(cv::Rect(0, 0, 16, 16)));
  return static_cast<int>(std::lround(m[0] / 4));
}

}  // namespace egonav::ui::testing
