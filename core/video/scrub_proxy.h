// Scrub proxies: a small copy of a video made for random access, as video
// editors make them. A seek in a phone's 1080p60 H.264 has to decode from the
// keyframe before the target, up to a second of full-size frames (150-300 ms
// on two cores); in the proxy (640 px wide, a keyframe every 8 frames) the
// same seek decodes at most 8 small frames, a few milliseconds. The studio
// shows the proxy's frame at once and the exact frame when its decode is done,
// and makes its thumbnails from the proxy.
//
// Frame k of the proxy is frame k of the source (every decoded frame is
// written, in order, at the source's nominal rate); the proxy's timestamps
// are therefore not the source's, and only its pixels are used.
//
// Proxies live in a cache folder under a name made from the source's absolute
// path, size, modification time and the proxy options, so an edited or
// replaced video gets a new proxy. They are written to a temporary name and
// renamed when complete: a cancelled or failed build leaves nothing behind.
//
//   ScrubProxyOptions o;                                  // 640 px, keyframe every 8 frames
//   fs::path proxy = ScrubProxyPath("walk.mp4", DefaultScrubProxyFolder(), o);
//   if (!fs::exists(proxy)) BuildScrubProxy("walk.mp4", proxy, o, progress);
//   auto source = OpenFrameSource(proxy);                 // frame k = source frame k
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>

#include "core/util/progress.h"

namespace egonav::video {

struct ScrubProxyOptions {
  int width_px = 640;               // proxy frame width; height keeps the aspect ratio (rounded to even)
  int keyframe_interval_frames = 8;  // longest run of frames a proxy seek decodes
  int crf = 20;                      // x264 constant rate factor of the proxy
  // Decode the source without its deblocking filter (VideoReadOptions::
  // skip_deblocking): about 10 % less CPU for the whole build, for a loss the
  // proxy's own encoding dwarfs (20 s 1080p60 walk: the proxy is 36.2 dB
  // from the exact 640 px frames, against 36.3 dB decoded exactly).
  bool skip_deblocking = true;
  void Check() const;               // throws Error naming the field
};

// $EGONAV_PROXY_DIR, else $XDG_CACHE_HOME/egonav/proxies, else
// ~/.cache/egonav/proxies, else the system temporary folder's egonav-proxies.
std::filesystem::path DefaultScrubProxyFolder();

// Where the proxy of `video` with `options` lives in `folder` (not created).
// Throws Error naming the video when it cannot be read (no size / time).
std::filesystem::path ScrubProxyPath(const std::filesystem::path& video, const std::filesystem::path& folder,
                                     const ScrubProxyOptions& options);

// Keeps a proxy folder within `max_total_bytes`: removes the proxies used
// longest ago (their modification time; TouchScrubProxy marks a use) until the
// rest fit, never `keep`, and the temporary files of builds that died (older
// than `stale_partial_age`). Other files are not touched. Returns the bytes
// removed.
uintmax_t PruneScrubProxyFolder(const std::filesystem::path& folder, uintmax_t max_total_bytes,
                                const std::filesystem::path& keep = {},
                                std::chrono::seconds stale_partial_age = std::chrono::hours(6));
// Marks a proxy as just used (for PruneScrubProxyFolder); best effort.
void TouchScrubProxy(const std::filesystem::path& proxy);

// Decodes `video` and writes its proxy to `proxy` (the folder is created).
// Reports progress as "proxy" frames; throws Cancelled when cancelled and
// Error naming the file on a decode or encode failure, leaving no file at
// `proxy` either way. Returns the number of frames written.
int64_t BuildScrubProxy(const std::filesystem::path& video, const std::filesystem::path& proxy,
                        const ScrubProxyOptions& options, const Progress& progress);

}  // namespace egonav::video
