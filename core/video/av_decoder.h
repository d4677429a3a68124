// Internal: decodes the best video stream of a file with libavformat and
// libavcodec (frame threads, one per core), and colour-converts only the
// frames it is asked for with libswscale, the way OpenCV 4.6's FFmpeg backend
// does (SWS_BICUBIC, BGR24), so that the pixels are the ones cv::VideoCapture
// gave; previews (ConvertScaledToBgr) are scaled in the same pass instead.
// Seeks land exactly on the keyframe asked for. Not part of the public API.
//
//   AvDecoder decoder("walk.mp4");                  // throws Error naming the file
//   decoder.SeekBackward(keyframe_ms);              // next frame: that keyframe
//   decoder.SkipNonReferenceBefore(target_ms);      // frames nobody needs are not decoded
//   while (decoder.Decode() && decoder.FrameMs() < target_ms) {}
//   decoder.ConvertToBgr(bgr);
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

#include "core/video/av_common.h"

namespace egonav::video::detail {

class AvDecoder {
 public:
  // Throws Error naming `path` when FFmpeg cannot open it or it holds no
  // decodable video stream.
  explicit AvDecoder(const std::filesystem::path& path);
  ~AvDecoder();
  AvDecoder(const AvDecoder&) = delete;
  AvDecoder& operator=(const AvDecoder&) = delete;

  // The container's view of the stream, as OpenCV 4.6 reported it.
  int Width() const;
  int Height() const;
  double NominalFps() const;      // av_guess_frame_rate
  int64_t FrameCountHint() const;  // nb_frames (less what an edit list hides), else duration x fps; -1 unknown
  std::string Codec() const;       // FourCC (codec tag), else FFmpeg's codec name
  // Counter-clockwise angle of the stream's display matrix (0 without one).
  double DisplayRotationDeg() const;

  // Decodes only keyframes from now on (skip_frame = AVDISCARD_NONKEY), for
  // keyframe previews: Decode() then returns the next keyframe.
  void DecodeKeyframesOnly(bool only) { keyframes_only_ = only; }
  // Skips the in-loop deblocking filter of the frames decoded from now on
  // (VideoReadOptions::skip_deblocking): faster, not exact.
  void SkipDeblocking(bool skip);

  // Decodes the next frame in presentation order (no colour conversion).
  // False at the end of the stream: after the end of file and the frames the
  // decoder still held, or at the first damage (a read error, a packet cut
  // short by truncation, a packet the decoder rejects).
  bool Decode();
  // The last decoded frame's presentation time, StreamTimeMs(pts) (the packet
  // index's formula); 0 for a frame without timestamp.
  double FrameMs() const;
  // The last decoded frame as BGR24 into `out` (reallocated only when its
  // size differs). Converting straight to GRAY8 would differ from BGR and
  // then grey (no clipping to RGB) and, in libswscale's generic path, be
  // slower at 1080p (3.6 ms against 2.2 + 0.8 ms).
  void ConvertToBgr(cv::Mat& out);
  // The last decoded frame scaled to `size` (SWS_AREA) as BGR24, in one
  // libswscale pass: for previews (scrub proxies, thumbnails), where a
  // full-size conversion followed by a resize would cost most of the decode.
  // Not the pixels ConvertToBgr + cv::resize give.
  void ConvertScaledToBgr(cv::Mat& out, cv::Size size);
  int FrameWidth() const;   // of the last decoded frame
  int FrameHeight() const;

  // Seeks the demuxer to the last keyframe at or before `ms` (by the
  // demuxer's index) and flushes the decoder. False where the demuxer cannot
  // seek; the position is then unspecified.
  bool SeekBackward(double ms);
  // Packets presented before `ms` are decoded without their non-reference
  // frames (AVDISCARD_NONREF): no later frame depends on those, so frames
  // from `ms` on are unchanged, and seeking to `ms` decodes less. -infinity
  // (the default) decodes everything.
  void SkipNonReferenceBefore(double ms);

 private:
  bool SendNextPacket();
  void RunConverter(SwsContext* sws, cv::Mat& out, cv::Size visible, int converted_rows);

  std::filesystem::path path_;
  AvInput input_;
  AvPtr<AVCodecContext> codec_;
  AvPtr<AVPacket> packet_;
  AvPtr<AVFrame> frame_;
  AvPtr<SwsContext> sws_;
  AvPtr<SwsContext> scaled_sws_;  // ConvertScaledToBgr's converter
  cv::Mat padded_;  // conversion buffer for sizes that need padding
  bool draining_ = false;   // the end-of-stream flush has been sent
  int decode_errors_ = 0;
  int64_t skip_before_pts_;  // stream timestamp; INT64_MIN: skip nothing
  bool keyframes_only_ = false;  // DecodeKeyframesOnly
};

}  // namespace egonav::video::detail
