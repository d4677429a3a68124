#include "core/video/frame_source.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <vector>

#include "core/util/error.h"
#include "core/video/image_folder_source.h"
#include "core/video/video_file_source.h"

namespace egonav::video {

std::string FileFingerprint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (!in || ec) throw Error("video", path.string(), "cannot be read to check which video it is");
  constexpr uintmax_t kPart = 1 << 20;
  uint64_t hash = 14695981039346656037ull;  // FNV-1a offset basis
  std::vector<char> buffer(kPart);
  auto mix = [&](uintmax_t offset, uintmax_t length) {
    in.seekg(static_cast<std::streamoff>(offset));
    in.read(buffer.data(), static_cast<std::streamsize>(length));
    for (std::streamsize i = 0; i < in.gcount(); ++i)
      hash = (hash ^ static_cast<unsigned char>(buffer[i])) * 1099511628211ull;  // FNV prime
  };
  mix(0, std::min(size, kPart));
  if (size > kPart) mix(std::max(kPart, size - kPart), std::min(kPart, size - kPart));
  char text[48];
  std::snprintf(text, sizeof text, "%ju-%016llx", size, static_cast<unsigned long long>(hash));
  return text;
}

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
