// Frame-by-frame input from a video file (anything FFmpeg decodes) or an image
// folder, with per-frame timestamps and rotation tags applied. Memory use does
// not depend on the video length.
//
//   auto source = egonav::video::OpenFrameSource("walk.mp4", {.resize_width_px = 640});
//   while (auto frame = source->Next()) { use(frame->image, frame->t_s); }
//   if (!source->EndWarning().empty()) ...  // e.g. truncated file
//
// Random access (a GUI timeline): Seek(i) then Next() gives exactly the frame
// and timestamp a sequential read gives as frame i. On a video file a seek
// jumps to the keyframe at or before the target and decodes forward (frames
// before the target are not converted, their non-reference frames not even
// decoded), which needs every frame's
// timestamp and the keyframes: a thread started at open learns them by
// demuxing the file's packets, without decoding (about 0.3 s for 10 minutes of
// 1080p60 from the page cache). A seek far past what is known waits for it;
// IndexFrames() waits for it too (or, for a file whose packets carry no usable
// timestamps, decodes everything once).
//
//   auto source = OpenFrameSource("walk.mp4");
//   source->Seek(12345); auto frame = source->Next();   // decodes at most one GOP
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "core/util/progress.h"

namespace egonav::video {

struct VideoFrame {
  int64_t index = 0;  // 0-based frame index in the source
  // Presentation timestamp in seconds (from the container; VFR-safe), for
  // every frame including the last few drained from the decoder at the end
  // (only frames without a timestamp of their own continue at the last frame
  // interval).
  double t_s = 0;
  cv::Mat image;      // BGR 8-bit (or gray if requested), rotation applied, resized if requested
};

struct VideoInfo {
  std::string path;
  bool is_image_folder = false;
  int source_width = 0, source_height = 0;  // decoded size after rotation, before resize
  int width = 0, height = 0;                // size of delivered frames
  double nominal_fps = 0;                   // container frame rate (folders: from timestamps)
  int64_t frame_count_hint = -1;            // container's frame count; may be wrong, -1 unknown
  int rotation_deg = 0;                     // clockwise rotation applied (0, 90, 180, 270)
  std::string codec;                        // FourCC or "images"
  bool times_from_folder_fps = false;       // numbered images: frame k is at k / folder_fps, not a time it carries
};

struct VideoReadOptions {
  int resize_width_px = 0;  // 0 = native; otherwise height follows the aspect ratio
  bool grayscale = false;   // deliver 8-bit single-channel frames
  // Video files, colour, shrinking: scale in the colour conversion itself
  // (one libswscale pass, area filter) instead of converting at full size and
  // resizing with OpenCV. Much cheaper for previews (scrub proxies,
  // thumbnails); the pixels differ slightly, so VO keeps the default.
  bool scale_while_converting = false;
  // Video files: skip the codec's in-loop deblocking filter (FFmpeg's
  // skip_loop_filter): about 30 % less decoding work for H.264. The frames
  // drift from the exact ones within each keyframe interval, since the later
  // frames predict from unfiltered ones (measured on a 1080p60 walk, shrunk
  // to 640 px: 41 dB PSNR at worst, 47.5 dB median, against the exact
  // frames), so only for previews; VO and the studio's exact frames keep it.
  bool skip_deblocking = false;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual const VideoInfo& Info() const = 0;
  // The next frame, or nullopt at the end of the stream.
  virtual std::optional<VideoFrame> Next() = 0;
  // Positions so that Next() returns frame `index` (pixels and t_s exactly as
  // in a sequential read). Returns false past the end (or for index < 0); the
  // source is then at the end of the stream and Next() returns nullopt.
  virtual bool Seek(int64_t index) = 0;
  // Learns every frame's timestamp so that later seeks anywhere are fast; the
  // frame count. Video files: from the demuxed packets (waits for the thread
  // started at open); files whose packets carry no usable timestamps decode
  // without colour conversion (roughly 1.5-2x real decode speed). Other
  // sources return at once. Thread-safe against one other thread using the
  // source; honours progress cancellation (throws Cancelled, keeping what was
  // indexed). -1: this source cannot index.
  virtual int64_t IndexFrames(const Progress& progress) {
    (void)progress;
    return -1;
  }
  // Empty after a clean end; otherwise why the stream ended early ("truncated:
  // decoded 812 of 1200 frames").
  virtual std::string EndWarning() const = 0;
  // Frames the decoder has produced since open, the ones a seek decodes on
  // its way to the target included (non-reference frames skipped before a
  // seek target are not decoded, so not counted): what reading and seeking
  // cost, in frames. -1 where not counted (image folders).
  virtual int64_t FramesDecoded() const { return -1; }
};

// Whether the name ends like a phone or camera video (.mp4, .mov, .m4v, .mkv,
// .avi, .webm, any case): what batch lists in a folder, and what a session
// path is mistaken for.
bool HasVideoExtension(const std::filesystem::path& path);

// A cheap identity of a file's contents: its size and a 64-bit FNV-1a hash
// of its first and last MiB, as "<bytes>-<16 hex digits>" (two videos of one
// length and frame count differ there: the container's header, the first
// frames). Throws Error naming the file when it cannot be read.
std::string FileFingerprint(const std::filesystem::path& path);

// Opens a video file or an image folder (TUM `rgb.txt`, or image files whose
// names are timestamps in seconds, or numbered files at `folder_fps`).
// Throws Error naming the path for missing, unreadable or undecodable input.
std::unique_ptr<FrameSource> OpenFrameSource(const std::filesystem::path& path,
                                             const VideoReadOptions& options = {},
                                             double folder_fps = 30.0);

}  // namespace egonav::video
