// Internal: FrameSource over a video file decoded by FFmpeg through OpenCV.
#pragma once

#include <filesystem>
#include <memory>

#include "core/video/frame_source.h"

namespace egonav::video::detail {

// Throws Error naming `path` when the file cannot be opened or holds no frame.
std::unique_ptr<FrameSource> OpenVideoFile(const std::filesystem::path& path,
                                           const VideoReadOptions& options);

// Clockwise rotation (0/90/180/270) that FFmpeg's autorotate applies for the
// angle OpenCV 4.6 reports as CAP_PROP_ORIENTATION_META. OpenCV reports the
// display matrix angle, which is counter-clockwise, and then rotates clockwise
// (opencv issue 22088); FFmpeg rotates counter-clockwise by that angle.
int ClockwiseRotationForMeta(double orientation_meta_deg);

}  // namespace egonav::video::detail
