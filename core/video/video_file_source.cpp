#include "core/video/video_file_source.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <opencv2/videoio.hpp>

#include "core/util/error.h"
#include "core/video/frame_convert.h"
#include "core/video/frame_index.h"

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

// Seek attempts (each one decodes from a keyframe) before falling back to
// decoding from the start.
constexpr int kSeekAttempts = 6;

// Random access on top of OpenCV 4.6's FFmpeg backend. `set(POS_FRAMES, n)`
// jumps to the keyframe before frame n-16 (counting frames as time x fps) and
// decodes forward to its estimate of n-1; the frame grabbed next is then
// recognised by its raw timestamp in the FrameIndex, which makes the result
// exact also for variable frame rate, where OpenCV's count is only an estimate.
class VideoFileSource : public FrameSource {
 public:
  VideoFileSource(std::filesystem::path path, const VideoReadOptions& options)
      : path_(std::move(path)), options_(options) {
    Open();
    info_.path = path_.string();
    info_.is_image_folder = false;
    info_.nominal_fps = capture_.get(cv::CAP_PROP_FPS);
    double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    info_.frame_count_hint = count > 0 ? static_cast<int64_t>(std::llround(count)) : -1;
    info_.rotation_deg = rotation_deg_;
    info_.codec = FourCcString(capture_.get(cv::CAP_PROP_FOURCC));
    index_ = std::make_unique<FrameIndex>(info_.nominal_fps);
    delivered_ = DeliveredSize(raw_size_.width, raw_size_.height, rotation_deg_, options_.resize_width_px);
    // Decode the first frame now so that "opens but holds no frame" is an
    // error at open time rather than an empty stream.
    if (!Step(true, &pending_, nullptr))
      throw Error("video", path_.string(), "contains no decodable video frame (corrupt or empty stream)");
    has_pending_ = true;
    info_.source_width = (rotation_deg_ % 180 == 0) ? raw_size_.width : raw_size_.height;
    info_.source_height = (rotation_deg_ % 180 == 0) ? raw_size_.height : raw_size_.width;
    info_.width = delivered_.width;
    info_.height = delivered_.height;
  }

  const VideoInfo& Info() const override { return info_; }

  std::optional<VideoFrame> Next() override {
    if (has_pending_) {
      has_pending_ = false;
      return std::move(pending_);
    }
    if (at_end_) return std::nullopt;
    VideoFrame frame;
    if (!Step(true, &frame, nullptr)) {
      index_->MarkComplete(next_index_);
      ReachEnd();
      return std::nullopt;
    }
    return frame;
  }

  bool Seek(int64_t index) override {
    if (index < 0) return false;
    if (has_pending_ && pending_.index == index) return true;
    has_pending_ = false;
    if (auto count = index_->CompleteCount(); count && index >= *count) {
      ReachEnd();
      return false;
    }
    at_end_ = false;
    PositionBefore(index);
    VideoFrame frame;
    bool on_track = DecodeUpTo(index, &frame, true);
    if (!on_track) {
      // The frames met on the way disagree with the index: decode from frame 0
      // (slow, but exact).
      Reopen();
      on_track = DecodeUpTo(index, &frame, false);
    }
    if (!on_track || at_end_) return false;
    pending_ = std::move(frame);
    has_pending_ = true;
    return true;
  }

  int64_t IndexFrames(const Progress& progress) override {
    if (auto count = index_->CompleteCount()) return *count;
    // Its own decoder, so that the caller's thread can go on reading.
    cv::VideoCapture capture(path_.string(), cv::CAP_FFMPEG);
    if (!capture.isOpened()) throw Error("video", path_.string(), "cannot be reopened to index its frames");
    int64_t total = info_.frame_count_hint;
    int64_t frames = 0;
    // grab() decodes but skips the conversion to BGR.
    while (capture.grab()) {
      index_->Record(frames, capture.get(cv::CAP_PROP_POS_MSEC));
      if (++frames % 64 == 0) progress.Update("index frames", frames, total);
    }
    index_->MarkComplete(frames);
    progress.Update("index frames", frames, frames);
    return index_->CompleteCount().value_or(frames);
  }

  std::string EndWarning() const override { return warning_; }

 private:
  // Opens (or reopens) the capture at frame 0.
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
    held_grab_ = false;
  }

  void Reopen() {
    Open();
    delivered_ = DeliveredSize(raw_size_.width, raw_size_.height, rotation_deg_, options_.resize_width_px);
  }

  // Decodes frame next_index_ (converted to the delivered image if
  // `retrieve`), records it in the index and advances.
  bool Step(bool retrieve, VideoFrame* frame, bool* mismatch) {
    if (!held_grab_ && !GrabNext()) return false;
    held_grab_ = false;
    if (retrieve) {
      if (!capture_.retrieve(raw_) || raw_.empty()) return false;
      if (raw_.cols != raw_size_.width || raw_.rows != raw_size_.height) {
        raw_size_ = raw_.size();
        delivered_ = DeliveredSize(raw_size_.width, raw_size_.height, rotation_deg_, options_.resize_width_px);
      }
      frame->image = ConvertFrame(raw_, rotation_deg_, delivered_, options_);
    }
    frame->t_s = index_->Record(next_index_, capture_.get(cv::CAP_PROP_POS_MSEC), mismatch);
    frame->index = next_index_++;
    max_decoded_ = std::max(max_decoded_, next_index_);
    return true;
  }

  // Decodes forward from next_index_ to frame `target` (converted, into
  // *frame). False only when `check` is set and a frame's raw timestamp
  // disagrees with the index; the end of the stream sets at_end_.
  bool DecodeUpTo(int64_t target, VideoFrame* frame, bool check) {
    bool mismatch = false;
    while (next_index_ <= target) {
      if (!Step(next_index_ == target, frame, check ? &mismatch : nullptr)) {
        index_->MarkComplete(next_index_);
        ReachEnd();
        return true;
      }
      if (mismatch) return false;
    }
    return true;
  }

  // OpenCV 4.6 refuses to grab once its own frame counter passes the
  // container's frame count. After a seek in a variable-frame-rate file that
  // counter (time x fps) can run ahead of the true frame number and end the
  // stream early; decoding again from the start gives an exact counter.
  bool GrabNext() {
    if (capture_.grab()) return true;
    if (capture_.get(cv::CAP_PROP_POS_FRAMES) <= static_cast<double>(next_index_)) return false;
    int64_t target = next_index_;
    Reopen();
    for (; next_index_ < target; ++next_index_)
      if (!capture_.grab()) return false;
    return capture_.grab();
  }

  // Leaves the capture at a frame <= target (next_index_), as close as cheaply
  // possible: decoding forward when the target is near ahead, otherwise a
  // keyframe seek to the last indexed frame <= target.
  void PositionBefore(int64_t target) {
    int64_t walk_limit = std::max<int64_t>(16, std::llround(0.75 * info_.nominal_fps));
    int64_t anchor = std::min(target, index_->Size() - 1);
    if (anchor >= next_index_ && anchor - next_index_ <= walk_limit) return;
    if (!SeekAtOrBefore(anchor)) Reopen();
  }

  // Keyframe seek landing on an indexed frame in (target - one GOP, target].
  // False when the landing cannot be identified (non-seekable stream, odd timestamps).
  bool SeekAtOrBefore(int64_t target) {
    double fps = info_.nominal_fps;
    if (!(fps > 0)) return false;
    // Frames drained at the end have no timestamp of their own: aim at the
    // last frame before them that can be recognised.
    int64_t aim = target;
    while (aim > 0 && !index_->At(aim).value_or(FrameIndex::Entry{}).matchable) --aim;
    std::optional<FrameIndex::Entry> entry = index_->At(aim), first = index_->At(0);
    int64_t n = aim;
    if (aim > 0 && entry && first)  // OpenCV's own frame number of `aim`
      n = std::min<int64_t>(aim, std::llround(fps * entry->raw_ms / 1000.0) - std::llround(fps * first->raw_ms / 1000.0));
    int64_t step = 16;
    for (int attempt = 0; attempt < kSeekAttempts; ++attempt, step *= 2) {
      if (n <= 0) {
        capture_.set(cv::CAP_PROP_POS_FRAMES, 0);
        next_index_ = 0;
        held_grab_ = false;
        return true;
      }
      held_grab_ = false;
      capture_.set(cv::CAP_PROP_POS_FRAMES, static_cast<double>(n));
      if (!capture_.grab()) {
        n -= step;
        continue;
      }
      // OpenCV grabbed frames up to its frame n-1 inside set(); this one is
      // the first whose timestamp it reports.
      std::optional<int64_t> landed = index_->FindByRawMs(capture_.get(cv::CAP_PROP_POS_MSEC), 1);
      if (landed && *landed <= target) {
        next_index_ = *landed;
        held_grab_ = true;
        return true;
      }
      int64_t next_n = n - step;
      if (landed) {  // overshot: OpenCV's count runs `ahead` frames before the truth here
        int64_t ahead = static_cast<int64_t>(std::llround(capture_.get(cv::CAP_PROP_POS_FRAMES))) - 1 - *landed;
        next_n = std::min(next_n, target + ahead);
      }
      n = next_n;
    }
    return false;
  }

  void ReachEnd() {
    at_end_ = true;
    int64_t hint = info_.frame_count_hint;
    int64_t decoded = index_->CompleteCount().value_or(std::max(max_decoded_, index_->Size()));
    if (hint > 0 && decoded < kTruncatedFraction * static_cast<double>(hint))
      warning_ = "truncated or corrupt: decoding stopped after " + std::to_string(decoded) + " of the " +
                 std::to_string(hint) + " frames the container announces";
  }

  const std::filesystem::path path_;
  const VideoReadOptions options_;
  cv::VideoCapture capture_;
  VideoInfo info_;  // fixed after construction (IndexFrames reads it from another thread)
  std::unique_ptr<FrameIndex> index_;
  int rotation_deg_ = 0;
  cv::Size raw_size_, delivered_;
  cv::Mat raw_;
  VideoFrame pending_;
  bool has_pending_ = false;
  int64_t next_index_ = 0;  // true frame number of the next frame the capture gives
  bool held_grab_ = false;  // the capture has grabbed frame next_index_ already (after a seek)
  bool at_end_ = false;
  int64_t max_decoded_ = 0;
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
