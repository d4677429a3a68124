#include "core/video/frame_source.h"

#include <algorithm>
#include <cctype>
#include <fstream>

#include "core/util/error.h"
#include "core/video/image_folder_source.h"
#include "core/video/video_file_source.h"

namespace egonav::video {

bool HasVideoExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  static const char* kExtensions[] = {".mp4", ".mov", ".m4v", ".mkv", ".avi", ".webm"};
  return std::any_of(std::begin(kExtensions), std::end(kExtensions), [&](const char* e) { return ext == e; });
}

std::unique_ptr<FrameSource> OpenFrameSource(const std::filesystem::path& path, const VideoReadOptions& options,
                                             double folder_fps) {
  namespace fs = std::filesystem;
  if (options.resize_width_px < 0) throw Error("video", path.string(), "resize_width_px must be >= 0");
  std::error_code ec;
  fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw Error("video", path.string(), "does not exist");
  if (fs::is_directory(status)) return detail::OpenImageFolder(path, options, folder_fps);
  if (!fs::is_regular_file(status)) throw Error("video", path.string(), "is not a regular file");
  if (fs::file_size(path, ec) == 0) throw Error("video", path.string(), "is empty (0 bytes)");
  if (!std::ifstream(path, std::ios::binary)) throw Error("video", path.string(), "cannot be read (permission denied?)");
  return detail::OpenVideoFile(path, options);
}

}  // namespace egonav::video
