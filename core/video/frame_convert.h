// Internal: turning a decoded frame into the delivered one (rotation, resize,
// grey) as cheaply as possible. Not part of the public API.
#pragma once

#include <opencv2/core.hpp>

#include "core/video/frame_source.h"

namespace egonav::video::detail {

// Size of delivered frames for a source of `width` x `height` pixels after a
// clockwise rotation of `rotation_deg`, resized to `resize_width_px` (0 = native).
cv::Size DeliveredSize(int width, int height, int rotation_deg, int resize_width_px);
// The size a frame is scaled to before a clockwise rotation of `rotation_deg`
// makes it `delivered`.
cv::Size SizeBeforeRotation(cv::Size delivered, int rotation_deg);

// decoded (BGR, as stored in the file) -> grey if requested, resized, rotated
// clockwise by `rotation_deg`. Grey conversion and resizing run before the
// rotation so that the expensive steps touch as few pixels as possible.
cv::Mat ConvertFrame(const cv::Mat& decoded, int rotation_deg, cv::Size delivered,
                     const VideoReadOptions& options);

}  // namespace egonav::video::detail
