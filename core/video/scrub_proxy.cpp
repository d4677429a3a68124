#include "core/video/scrub_proxy.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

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

// An absolute path from the environment, else empty (XDG: relative ones are ignored).
fs::path FromEnv(const char* name) {
  const char* value = std::getenv(name);
  const fs::path path = value ? fs::path(value) : fs::path();
  return path.is_absolute() ? path : fs::path();
}

// Bumped when proxies are made differently, so that old ones are not used.
constexpr const char* kProxyFormat = "egonav-scrub-proxy-1";

// A temporary name of this build's own: two builders of one proxy (two
// studios, or the studio and `egonav proxy`) never write the same file.
fs::path PartialName(const fs::path& proxy) {
  static std::atomic<uint64_t> counter{0};
  std::ostringstream suffix;
  suffix << '.' << ::getpid() << '-' << counter++ << ".partial";
  fs::path partial = proxy;
  partial += suffix.str();
  return partial;
}

// Flushes the finished file to disk before it gets its final name, so that a
// crash of the machine cannot leave a complete-looking name on a short file.
void SyncFile(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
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
  // weakly_canonical: ./walk.mp4, ../x/walk.mp4 and a symlink name the same proxy.
  fs::path absolute = fs::weakly_canonical(fs::absolute(video, ec), ec);
  if (ec) absolute = fs::absolute(video, ec);
  const auto size = fs::file_size(video, ec);
  if (ec) throw Error("video", video.string(), "cannot read its size for a scrub proxy: " + ec.message());
  const auto modified = fs::last_write_time(video, ec);
  if (ec) throw Error("video", video.string(), "cannot read its modification time: " + ec.message());
  std::ostringstream key;
  key << kProxyFormat << '|' << absolute.string() << '|' << size << '|' << modified.time_since_epoch().count() << '|'
      << options.width_px << '|' << options.keyframe_interval_frames << '|' << options.crf << '|' << options.skip_deblocking;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(Fnv1a(key.str())));
  return folder / (absolute.stem().string() + "-" + hex + ".proxy.mp4");
}

uintmax_t PruneScrubProxyFolder(const fs::path& folder, uintmax_t max_total_bytes, const fs::path& keep,
                                std::chrono::seconds stale_partial_age) {
  struct Proxy {
    fs::path path;
    fs::file_time_type used;
    uintmax_t bytes;
  };
  std::vector<Proxy> proxies;
  uintmax_t total = 0, removed = 0;
  const auto now = fs::file_time_type::clock::now();
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    const auto time = entry.last_write_time(ec);
    const uintmax_t bytes = entry.is_regular_file(ec) ? entry.file_size(ec) : 0;
    if (ec) continue;
    const bool partial = name.find(".proxy.mp4.") != std::string::npos &&
                         (name.ends_with(".partial") || name.ends_with(".partial.ffmpeg.log"));
    if (partial) {
      if (now - time > stale_partial_age && fs::remove(entry.path(), ec)) removed += bytes;
    } else if (name.ends_with(".proxy.mp4")) {
      proxies.push_back({entry.path(), time, bytes});
      total += bytes;
    }
  }
  std::sort(proxies.begin(), proxies.end(), [](const Proxy& a, const Proxy& b) { return a.used < b.used; });
  for (const Proxy& p : proxies) {
    if (total <= max_total_bytes) break;
    if (fs::equivalent(p.path, keep, ec) || !fs::remove(p.path, ec)) continue;
    total -= p.bytes;
    removed += p.bytes;
  }
  return removed;
}

void TouchScrubProxy(const fs::path& proxy) {
  std::error_code ec;
  fs::last_write_time(proxy, fs::file_time_type::clock::now(), ec);
}

int64_t BuildScrubProxy(const fs::path& video, const fs::path& proxy, const ScrubProxyOptions& options,
                        const Progress& progress) {
  options.Check();
  std::unique_ptr<FrameSource> source =
      OpenFrameSource(video, {.resize_width_px = options.width_px,
                              .scale_while_converting = true,
                              .skip_deblocking = options.skip_deblocking});
  const VideoInfo& info = source->Info();
  const double fps = info.nominal_fps > 0 ? info.nominal_fps : 30.0;
  const int width = info.width + (info.width & 1), height = info.height + (info.height & 1);
  std::error_code ec;
  fs::create_directories(proxy.parent_path(), ec);
  if (ec) throw Error("scrub proxy", proxy.parent_path().string(), "cannot create the folder: " + ec.message());
  const fs::path partial = PartialName(proxy);
  VideoEncodeOptions encode;
  encode.crf = options.crf;
  encode.preset = "superfast";
  encode.keyframe_interval_s = std::min(60.0, options.keyframe_interval_frames / fps);
  int64_t frames = 0;
  {
    Mp4Writer writer(partial, width, height, fps, encode);  // removes `partial` unless closed
    cv::Mat resized;
    while (auto frame = source->Next()) {
      if (frame->image.cols == width && frame->image.rows == height) {
        writer.Write(frame->image);
      } else {  // an odd size (or a stream that changes size midway)
        cv::resize(frame->image, resized, cv::Size(width, height), 0, 0, cv::INTER_AREA);
        writer.Write(resized);
      }
      progress.Update("proxy", ++frames, info.frame_count_hint);
    }
    if (frames == 0) throw Error("video", video.string(), "has no decodable frame to make a scrub proxy of");
    writer.Close();
  }
  SyncFile(partial);
  fs::rename(partial, proxy, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(partial, ec);
    throw Error("scrub proxy", proxy.string(), "cannot rename the finished proxy into place: " + why);
  }
  return frames;
}

}  // namespace egonav::video
