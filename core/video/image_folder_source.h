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
};

// The frames of an image folder, in order, with timestamps:
//  1. `rgb.txt` (TUM RGB-D: "timestamp relative/path" lines, '#' comments);
//  2. otherwise image files whose names are timestamps in seconds
//     ("1341847980.722988.png"), sorted by time;
//  3. otherwise image files sorted by the number in their name, at `folder_fps`.
// Throws Error naming the folder when it holds no image.
std::vector<FolderEntry> ListImageFolder(const std::filesystem::path& dir, double folder_fps);

std::unique_ptr<FrameSource> OpenImageFolder(const std::filesystem::path& dir, const VideoReadOptions& options,
                                             double folder_fps);

}  // namespace egonav::video::detail
