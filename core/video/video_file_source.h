// Internal: FrameSource over a video file decoded by FFmpeg (libavformat +
// libavcodec + libswscale, see av_decoder.h).
#pragma once

#include <filesystem>
#include <memory>

#include "core/video/frame_source.h"

namespace egonav::video::detail {

// Throws Error naming `path` when the file cannot be opened or holds no frame.
std::unique_ptr<FrameSource> OpenVideoFile(const std::filesystem::path& path,
                                           const VideoReadOptions& options);

// Clockwise rotation (0/90/180/270) that FFmpeg's autorotate applies for a
// display matrix angle (av_display_rotation_get, counter-clockwise; what
// OpenCV 4.6 reports as CAP_PROP_ORIENTATION_META and then wrongly rotates
// clockwise by, opencv issue 22088): FFmpeg rotates counter-clockwise by it.
int ClockwiseRotationForMeta(double orientation_meta_deg);

}  // namespace egonav::video::detail
