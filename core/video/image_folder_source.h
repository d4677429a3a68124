// Internal: FrameSource over a folder of images.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/video/frame_source.h"

namespace egonav::video::detail {

struct FolderEntry {
  std::filesystem::path file;
  double t_s = 0;
  bool numbered = false;  // t_s is its place in the folder over folder_fps (case 3 below)
};

// The frames of an image folder, in order, with timestamps:
//  1. `rgb.txt` (TUM RGB-D: "timestamp relative/path" lines, '#' comments);
//  2. otherwise image files whose names are timestamps, sorted by time:
//     seconds with a decimal point ("1341847980.722988.png"; after a prefix,
//     9 digits or more: "frame_1341847980.722988.png"), or integer Unix milli-, micro- or
//     nanoseconds (13, 16 or 19 digits: "1341847980722988000.png");
//  3. otherwise image files in the natural order of their names (numbers
//     compare as numbers: "frame_9" before "frame_10"), at `folder_fps`.
// Hidden files (".name", macOS's "._name") are left out.
// Throws Error naming the folder when it holds no image.
std::vector<FolderEntry> ListImageFolder(const std::filesystem::path& dir, double folder_fps);

std::unique_ptr<FrameSource> OpenImageFolder(const std::filesystem::path& dir, const VideoReadOptions& options,
                                             double folder_fps);

}  // namespace egonav::video::detail
