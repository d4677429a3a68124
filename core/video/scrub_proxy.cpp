#include "core/video/scrub_proxy.h"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <system_error>

#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "core/video/frame_source.h"
#include "core/video/video_writer.h"

namespace egonav::video {
namespace fs = std::filesystem;

namespace {

// FNV-1a: a name that stays the same across builds and runs (std::hash need not).
uint64_t Fnv1a(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

fs::path FromEnv(const char* name) {
  const char* value = std::getenv(name);
  return value && *value ? fs::path(value) : fs::path();
}

}  // namespace

void ScrubProxyOptions::Check() const {
  if (width_px < 16 || width_px > 4096 || width_px % 2)
    throw Error("scrub proxy options", "width_px", "must be an even number of pixels in [16, 4096]");
  if (keyframe_interval_frames < 1 || keyframe_interval_frames > 600)
    throw Error("scrub proxy options", "keyframe_interval_frames", "must be in [1, 600] frames");
  if (crf < 0 || crf > 51) throw Error("scrub proxy options", "crf", "must be between 0 and 51");
}

fs::path DefaultScrubProxyFolder() {
  if (fs::path dir = FromEnv("EGONAV_PROXY_DIR"); !dir.empty()) return dir;
  if (fs::path cache = FromEnv("XDG_CACHE_HOME"); !cache.empty()) return cache / "egonav" / "proxies";
  if (fs::path home = FromEnv("HOME"); !home.empty()) return home / ".cache" / "egonav" / "proxies";
  return fs::temp_directory_path() / "egonav-proxies";
}

fs::path ScrubProxyPath(const fs::path& video, const fs::path& folder, const ScrubProxyOptions& options) {
  options.Check();
  std::error_code ec;
  const fs::path absolute = fs::absolute(video, ec);
  const auto size = fs::file_size(video, ec);
  if (ec) throw Error("video", video.string(), "cannot read its size for a scrub proxy: " + ec.message());
  const auto modified = fs::last_write_time(video, ec);
  if (ec) throw Error("video", video.string(), "cannot read its modification time: " + ec.message());
  const std::string key = absolute.string() + '|' + std::to_string(size) + '|' +
                          std::to_string(modified.time_since_epoch().count()) + '|' + std::to_string(options.width_px) +
                          '|' + std::to_string(options.keyframe_interval_frames) + '|' + std::to_string(options.crf);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(Fnv1a(key)));
  return folder / (video.stem().string() + "-" + hex + ".proxy.mp4");
}

int64_t BuildScrubProxy(const fs::path& video, const fs::path& proxy, const ScrubProxyOptions& options,
                        const Progress& progress) {
  options.Check();
  std::unique_ptr<FrameSource> source = OpenFrameSource(video, {.resize_width_px = options.width_px});
  const VideoInfo& info = source->Info();
  const double fps = info.nominal_fps > 0 ? info.nominal_fps : 30.0;
  const int width = info.width + (info.width & 1), height = info.height + (info.height & 1);
  std::error_code ec;
  fs::create_directories(proxy.parent_path(), ec);
  if (ec) throw Error("scrub proxy", proxy.parent_path().string(), "cannot create the folder: " + ec.message());
  fs::path partial = proxy;
  partial += ".partial";
  VideoEncodeOptions encode;
  encode.crf = options.crf;
  encode.preset = "superfast";
  encode.keyframe_interval_s = options.keyframe_interval_frames / fps;
  int64_t frames = 0;
  {
    Mp4Writer writer(partial, width, height, fps, encode);  // removes `partial` unless closed
    cv::Mat even;
    while (auto frame = source->Next()) {
      if (frame->image.cols == width && frame->image.rows == height) {
        writer.Write(frame->image);
      } else {  // odd size or gray: pad to an even size, in colour
        cv::Mat colour = frame->image;
        if (colour.channels() == 1) cv::cvtColor(colour, colour, cv::COLOR_GRAY2BGR);
        cv::copyMakeBorder(colour, even, 0, height - colour.rows, 0, width - colour.cols, cv::BORDER_REPLICATE);
        writer.Write(even);
      }
      progress.Update("proxy", ++frames, info.frame_count_hint);
    }
    if (frames == 0) throw Error("video", video.string(), "has no decodable frame to make a scrub proxy of");
    writer.Close();
  }
  fs::rename(partial, proxy, ec);
  if (ec) {
    fs::remove(partial, ec);
    throw Error("scrub proxy", proxy.string(), "cannot rename the finished proxy into place");
  }
  return frames;
}

}  // namespace egonav::video
