#include "core/video/video_file_source.h"

#include <cmath>

#include <opencv2/videoio.hpp>

#include "core/util/error.h"
#include "core/video/frame_convert.h"

namespace egonav::video::detail {
namespace {

std::string FourCcString(double fourcc) {
  auto v = static_cast<uint32_t>(fourcc);
  std::string s;
  for (int i = 0; i < 4; ++i) {
    char c = static_cast<char>((v >> (8 * i)) & 0xff);
    if (c >= 32 && c < 127) s += c;
  }
  return s.empty() ? "unknown" : s;
}

// Fewer decoded frames than this fraction of the container's count means the
// file was cut short (containers round their count; a few frames of slack).
constexpr double kTruncatedFraction = 0.95;

class VideoFileSource : public FrameSource {
 public:
  VideoFileSource(std::filesystem::path path, const VideoReadOptions& options)
      : path_(std::move(path)), options_(options) {
    Open();
    // Decode the first frame now so that "opens but holds no frame" is an
    // error at open time rather than an empty stream.
    if (!Decode(&pending_))
      throw Error("video", path_.string(), "contains no decodable video frame (corrupt or empty stream)");
    has_pending_ = true;
    info_.source_width = (rotation_deg_ % 180 == 0) ? pending_.image.cols : pending_.image.rows;
    info_.source_height = (rotation_deg_ % 180 == 0) ? pending_.image.rows : pending_.image.cols;
    delivered_ = DeliveredSize(raw_size_.width, raw_size_.height, rotation_deg_, options_.resize_width_px);
    pending_.image = ConvertFrame(pending_.image, rotation_deg_, delivered_, options_);
    info_.width = delivered_.width;
    info_.height = delivered_.height;
  }

  const VideoInfo& Info() const override { return info_; }

  std::optional<VideoFrame> Next() override {
    if (has_pending_) {
      has_pending_ = false;
      return std::move(pending_);
    }
    VideoFrame frame;
    if (!Decode(&frame)) {
      FinishStream();
      return std::nullopt;
    }
    frame.image = ConvertFrame(frame.image, rotation_deg_, delivered_, options_);
    return frame;
  }

  bool Seek(int64_t index) override {
    if (index < 0) return false;
    if (has_pending_ && pending_.index == index) return true;
    // Exact for variable frame rate: count frames instead of trusting the
    // container's time-to-index mapping. Backward seeks reopen the file.
    if (has_pending_ || index < next_index_) {
      has_pending_ = false;
      Open();
    }
    while (next_index_ < index) {
      if (!capture_.grab()) {
        FinishStream();
        return false;
      }
      NextTimestamp();
      ++next_index_;
      max_decoded_ = std::max(max_decoded_, next_index_);
    }
    VideoFrame frame;
    if (!Decode(&frame)) {
      FinishStream();
      return false;
    }
    frame.image = ConvertFrame(frame.image, rotation_deg_, delivered_, options_);
    pending_ = std::move(frame);
    has_pending_ = true;
    return true;
  }

  std::string EndWarning() const override { return warning_; }

 private:
  void Open() {
    capture_.release();
    capture_.open(path_.string(), cv::CAP_FFMPEG);
    if (!capture_.isOpened())
      throw Error("video", path_.string(), "is not a video FFmpeg can decode (corrupt or unsupported format)");
    capture_.set(cv::CAP_PROP_ORIENTATION_AUTO, 0);
    rotation_deg_ = ClockwiseRotationForMeta(capture_.get(cv::CAP_PROP_ORIENTATION_META));
    raw_size_ = {static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_WIDTH)),
                 static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT))};
    next_index_ = 0;
    last_t_s_ = 0;
    last_dt_s_ = 0;
    info_.path = path_.string();
    info_.is_image_folder = false;
    info_.nominal_fps = capture_.get(cv::CAP_PROP_FPS);
    double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    info_.frame_count_hint = count > 0 ? static_cast<int64_t>(std::llround(count)) : -1;
    info_.rotation_deg = rotation_deg_;
    info_.codec = FourCcString(capture_.get(cv::CAP_PROP_FOURCC));
  }

  bool Decode(VideoFrame* frame) {
    if (!capture_.read(raw_)) return false;
    if (raw_.empty()) return false;
    if (raw_.cols != raw_size_.width || raw_.rows != raw_size_.height) {
      raw_size_ = raw_.size();
      delivered_ = DeliveredSize(raw_size_.width, raw_size_.height, rotation_deg_, options_.resize_width_px);
    }
    frame->t_s = NextTimestamp();
    frame->index = next_index_++;
    frame->image = raw_;
    max_decoded_ = std::max(max_decoded_, next_index_);
    return true;
  }

  // Presentation time of the frame just grabbed. OpenCV 4.6 reports 0 for the
  // frames drained from the decoder at the end of the stream (their packets
  // carry no dts); those get the last frame interval added instead.
  double NextTimestamp() {
    double t = capture_.get(cv::CAP_PROP_POS_MSEC) / 1000.0;
    if (next_index_ > 0 && !(t > last_t_s_)) {
      double fps = info_.nominal_fps > 0 ? info_.nominal_fps : 30.0;
      t = last_t_s_ + (last_dt_s_ > 0 ? last_dt_s_ : 1.0 / fps);
    } else if (next_index_ > 0) {
      last_dt_s_ = t - last_t_s_;
    }
    last_t_s_ = t;
    return t;
  }

  void FinishStream() {
    int64_t hint = info_.frame_count_hint;
    if (hint > 0 && max_decoded_ < kTruncatedFraction * static_cast<double>(hint) && max_decoded_ == next_index_)
      warning_ = "truncated or corrupt: decoding stopped after " + std::to_string(max_decoded_) + " of the " +
                 std::to_string(hint) + " frames the container announces";
  }

  std::filesystem::path path_;
  VideoReadOptions options_;
  cv::VideoCapture capture_;
  VideoInfo info_;
  int rotation_deg_ = 0;
  cv::Size raw_size_, delivered_;
  cv::Mat raw_;
  VideoFrame pending_;
  bool has_pending_ = false;
  int64_t next_index_ = 0;
  int64_t max_decoded_ = 0;
  double last_t_s_ = 0, last_dt_s_ = 0;
  std::string warning_;
};

}  // namespace

int ClockwiseRotationForMeta(double orientation_meta_deg) {
  int ccw = static_cast<int>(std::lround(orientation_meta_deg));
  int quarter = ((ccw % 360) + 360) % 360;
  quarter = (quarter + 45) / 90 * 90 % 360;  // only multiples of 90 degrees are supported
  return (360 - quarter) % 360;
}

std::unique_ptr<FrameSource> OpenVideoFile(const std::filesystem::path& path, const VideoReadOptions& options) {
  return std::make_unique<VideoFileSource>(path, options);
}

}  // namespace egonav::video::detail
