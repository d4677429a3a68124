// H.264 MP4 writing through the ffmpeg command-line tool (libx264): raw BGR
// frames are piped to an ffmpeg child process. Debian's OpenCV cannot be
// relied on to have an H.264 encoder behind cv::VideoWriter, and the CLI
// gives control over CRF and preset.
//
//   Mp4Writer writer(path, 1920, 1080, 60.0, {});   // starts ffmpeg
//   for (...) writer.Write(bgr_frame);               // CV_8UC3, width x height
//   writer.Close();                                  // waits; throws if ffmpeg failed
// Destroying an unclosed writer stops ffmpeg and removes the partial file.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace egonav::video {

struct VideoEncodeOptions {
  int crf = 20;                       // x264 constant rate factor (0 = lossless .. 51); 18-23 look clean
  std::string preset = "veryfast";    // x264 preset (ultrafast .. veryslow): speed vs size
  // Longest distance between keyframes, seconds (x264 -g = round(this x fps)).
  // Phones write one about every second; x264's own default (250 frames, 4 s
  // at 60 fps) makes a random seek decode up to 4 s of video.
  double keyframe_interval_s = 1.0;
  std::string ffmpeg = "ffmpeg";      // ffmpeg executable (looked up on PATH)
  void Check() const;
};
nlohmann::json ToJson(const VideoEncodeOptions& options);
VideoEncodeOptions VideoEncodeOptionsFromJson(const nlohmann::json& j, const std::string& where);

class Mp4Writer {
 public:
  // width and height must be even (4:2:0 chroma).
  Mp4Writer(std::filesystem::path path, int width, int height, double fps, const VideoEncodeOptions& options);
  ~Mp4Writer();
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  void Write(const cv::Mat& bgr);
  void Close();
  int frames_written() const { return frames_; }

 private:
  [[noreturn]] void Fail(const std::string& problem);
  std::string LogTail() const;

  std::filesystem::path path_, log_path_;
  int width_, height_;
  int fd_ = -1;
  int pid_ = -1;
  int frames_ = 0;
};

}  // namespace egonav::video
