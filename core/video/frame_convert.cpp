#include "core/video/frame_convert.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace egonav::video::detail {

cv::Size DeliveredSize(int width, int height, int rotation_deg, int resize_width_px) {
  bool swap = rotation_deg == 90 || rotation_deg == 270;
  int w = swap ? height : width, h = swap ? width : height;
  if (resize_width_px <= 0 || resize_width_px == w) return {w, h};
  int new_h = std::max(1, static_cast<int>(std::lround(static_cast<double>(h) * resize_width_px / w)));
  return {resize_width_px, new_h};
}

cv::Size SizeBeforeRotation(cv::Size delivered, int rotation_deg) {
  const bool swap = rotation_deg == 90 || rotation_deg == 270;
  return swap ? cv::Size(delivered.height, delivered.width) : delivered;
}

cv::Mat ConvertFrame(const cv::Mat& decoded, int rotation_deg, cv::Size delivered,
                     const VideoReadOptions& options) {
  cv::Mat image = decoded;
  if (options.grayscale && image.channels() != 1) {
    cv::Mat gray;
    cv::cvtColor(image, gray, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    image = gray;
  } else if (!options.grayscale && image.channels() == 1) {
    cv::Mat bgr;
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
    image = bgr;
  } else if (!options.grayscale && image.channels() == 4) {
    cv::Mat bgr;
    cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
    image = bgr;
  }
  const cv::Size before_rotation = SizeBeforeRotation(delivered, rotation_deg);
  if (image.size() != before_rotation) {
    cv::Mat resized;
    bool shrink = before_rotation.width < image.cols;
    cv::resize(image, resized, before_rotation, 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
    image = resized;
  }
  if (rotation_deg != 0) {
    cv::Mat rotated;
    int code = rotation_deg == 90 ? cv::ROTATE_90_CLOCKWISE
               : rotation_deg == 180 ? cv::ROTATE_180 : cv::ROTATE_90_COUNTERCLOCKWISE;
    cv::rotate(image, rotated, code);
    image = rotated;
  }
  // The decoder may reuse its buffer: never hand it out.
  return image.data == decoded.data ? image.clone() : image;
}

}  // namespace egonav::video::detail
