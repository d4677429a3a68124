#include "tests/video/video_fixtures.h"

#include <cstdlib>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace egonav::video::testing {

constexpr int kBits = 8, kBlock = 20, kBarY = 70;

cv::Mat IndexedFrame(int index) {
  cv::Mat image(kHeight, kWidth, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::rectangle(image, cv::Rect(0, 0, 40, 30), cv::Scalar(255, 255, 255), cv::FILLED);
  for (int b = 0; b < kBits; ++b) {
    bool on = (index >> b) & 1;
    cv::rectangle(image, cv::Rect(b * kBlock, kBarY, kBlock, kBlock),
                  on ? cv::Scalar(230, 230, 230) : cv::Scalar(0, 0, 0), cv::FILLED);
  }
  return image;
}

int DecodeIndex(const cv::Mat& image) {
  cv::Mat gray = image;
  if (image.channels() == 3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  double sx = gray.cols / static_cast<double>(kWidth), sy = gray.rows / static_cast<double>(kHeight);
  int index = 0;
  for (int b = 0; b < kBits; ++b) {
    cv::Rect inner(static_cast<int>((b * kBlock + 5) * sx), static_cast<int>((kBarY + 5) * sy),
                   static_cast<int>(10 * sx), static_cast<int>(10 * sy));
    if (cv::mean(gray(inner))[0] > 128) index |= 1 << b;
  }
  return index;
}

cv::Point2d MarkerCentre(const cv::Mat& image) {
  cv::Mat gray = image;
  if (image.channels() == 3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  cv::Mat mask = gray > 245;
  cv::Moments m = cv::moments(mask, true);
  if (m.m00 <= 0) return {-1, -1};
  return {m.m10 / m.m00, m.m01 / m.m00};
}

int RunShell(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

void MakeVideo(const std::filesystem::path& out, int frames, double fps, const std::string& extra) {
  std::filesystem::path dir = out.parent_path() / (out.stem().string() + "_png");
  std::filesystem::create_directories(dir);
  for (int i = 0; i < frames; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "f%04d.png", i);
    cv::imwrite((dir / name).string(), IndexedFrame(i));
  }
  std::string cmd = "ffmpeg -y -loglevel error -framerate " + std::to_string(fps) + " -i '" +
                    (dir / "f%04d.png").string() + "' -c:v libx264 -pix_fmt yuv420p -g 10 -crf 18 " + extra +
                    " '" + out.string() + "'";
  if (RunShell(cmd) != 0) throw std::runtime_error("ffmpeg failed: " + cmd);
  std::filesystem::remove_all(dir);
}

void MakeTestsrcVideo(const std::filesystem::path& out, int frames, double fps, int width, int height,
                      const std::string& extra) {
  std::string cmd = "ffmpeg -y -loglevel error -f lavfi -i testsrc2=size=" + std::to_string(width) + "x" +
                    std::to_string(height) + ":rate=" + std::to_string(fps) + " -frames:v " +
                    std::to_string(frames) + " -c:v libx264 -preset veryfast -pix_fmt yuv420p " + extra + " '" +
                    out.string() + "'";
  if (RunShell(cmd) != 0) throw std::runtime_error("ffmpeg failed: " + cmd);
}

}  // namespace egonav::video::testing
