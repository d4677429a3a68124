#include "core/video/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/util/error.h"
#include "core/util/json_io.h"

extern char** environ;

namespace egonav::video {

namespace {

// Writes everything, with SIGPIPE blocked for this thread so that an ffmpeg
// that died gives EPIPE instead of killing the process; a SIGPIPE raised here
// is consumed before the mask is restored.
bool WriteAll(int fd, const uint8_t* data, size_t size) {
  sigset_t pipe_set, old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  bool ok = true;
  while (size > 0) {
    ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      ok = false;
      break;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  if (!ok) {
    struct timespec zero = {0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  return ok;
}

std::string FpsString(double fps) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", fps);
  return buf;
}

}  // namespace

void VideoEncodeOptions::Check() const {
  if (crf < 0 || crf > 51) throw Error("video options", "crf", "must be between 0 and 51");
  static const char* kPresets[] = {"ultrafast", "superfast", "veryfast", "faster", "fast",
                                   "medium", "slow", "slower", "veryslow"};
  bool known = false;
  for (const char* p : kPresets) known = known || preset == p;
  if (!known) throw Error("video options", "preset", "unknown x264 preset '" + preset + "'");
  if (ffmpeg.empty()) throw Error("video options", "ffmpeg", "must name the ffmpeg executable");
  if (!(keyframe_interval_s > 0) || keyframe_interval_s > 60)
    throw Error("video options", "keyframe_interval_s", "must be a number of seconds in (0, 60]");
}

nlohmann::json ToJson(const VideoEncodeOptions& o) {
  return {{"crf", o.crf}, {"preset", o.preset}, {"ffmpeg", o.ffmpeg}, {"keyframe_interval_s", o.keyframe_interval_s}};
}

VideoEncodeOptions VideoEncodeOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  VideoEncodeOptions o;
  JsonFields f(j, "video options", where, "video.");
  f.Optional("crf", o.crf);
  f.Optional("preset", o.preset);
  f.Optional("ffmpeg", o.ffmpeg);
  f.Optional("keyframe_interval_s", o.keyframe_interval_s);
  f.RejectUnknown();
  return o;
}

Mp4Writer::Mp4Writer(std::filesystem::path path, int width, int height, double fps, const VideoEncodeOptions& o)
    : path_(std::move(path)), width_(width), height_(height) {
  o.Check();
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw Error("video", path_.string(), "frame size must be positive and even for H.264 4:2:0");
  if (!(fps > 0)) throw Error("video", path_.string(), "frame rate must be positive");
  log_path_ = path_;
  log_path_ += ".ffmpeg.log";
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const long keyint = std::max(1L, std::lround(o.keyframe_interval_s * fps));
  std::vector<std::string> args = {o.ffmpeg, "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "bgr24", "-s", size, "-r", FpsString(fps),
                                   "-i", "pipe:0", "-an", "-c:v", "libx264", "-preset", o.preset,
                                   "-crf", std::to_string(o.crf), "-g", std::to_string(keyint), "-pix_fmt", "yuv420p",
                                   "-movflags", "+faststart", "-f", "mp4", path_.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw Error("video", path_.string(), "cannot create a pipe to ffmpeg");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid;
  int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    std::error_code ec;
    std::filesystem::remove(log_path_, ec);
    throw Error("video", path_.string(), "cannot start '" + o.ffmpeg + "': " + std::strerror(rc) +
                                             " (install ffmpeg with libx264)");
  }
  pid_ = pid;
  fd_ = fds[1];
}

Mp4Writer::~Mp4Writer() {
  if (pid_ > 0) {
    if (fd_ >= 0) ::close(fd_);
    // SIGKILL: the file is removed anyway, and after SIGTERM ffmpeg would
    // first finish it (the +faststart pass rewrites it whole) while the
    // caller, perhaps a UI thread, waits.
    ::kill(pid_, SIGKILL);
    int status;
    ::waitpid(pid_, &status, 0);
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  std::error_code ec;
  std::filesystem::remove(log_path_, ec);
}

std::string Mp4Writer::LogTail() const {
  std::ifstream in(log_path_);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

void Mp4Writer::Fail(const std::string& problem) {
  std::string detail = LogTail();
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  std::error_code ec;
  std::filesystem::remove(path_, ec);
  throw Error("video", path_.string(), problem + (detail.empty() ? "" : ": ffmpeg says: " + detail));
}

void Mp4Writer::Write(const cv::Mat& bgr) {
  if (fd_ < 0) throw Error("video", path_.string(), "writer is closed");
  if (bgr.type() != CV_8UC3 || bgr.cols != width_ || bgr.rows != height_)
    throw Error("video", path_.string(), "frame must be CV_8UC3 " + std::to_string(width_) + "x" + std::to_string(height_));
  const size_t row_bytes = static_cast<size_t>(width_) * 3;
  if (bgr.isContinuous()) {
    if (!WriteAll(fd_, bgr.data, row_bytes * height_)) Fail("ffmpeg stopped reading frames");
  } else {
    for (int y = 0; y < height_; ++y)
      if (!WriteAll(fd_, bgr.ptr<uint8_t>(y), row_bytes)) Fail("ffmpeg stopped reading frames");
  }
  ++frames_;
}

void Mp4Writer::Close() {
  if (pid_ <= 0) return;
  ::close(fd_);
  fd_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string detail = LogTail();
    std::error_code ec;
    std::filesystem::remove(path_, ec);
    throw Error("video", path_.string(),
                "ffmpeg failed to encode the video" + (detail.empty() ? "" : ": " + detail));
  }
  std::error_code ec;
  std::filesystem::remove(log_path_, ec);
}

}  // namespace egonav::video
