#include "core/video/video_file_source.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include <opencv2/videoio.hpp>

#include "core/util/error.h"
#include "core/video/frame_convert.h"
#include "core/video/frame_index.h"
#include "core/video/packet_index.h"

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

// OpenCV 4.6's set(POS_FRAMES, n) seeks to the keyframe before frame
// n - kOpenCvSeekMargin (cap_ffmpeg_impl.hpp, seek()).
constexpr int64_t kOpenCvSeekMargin = 16;

// Random access on top of OpenCV 4.6's FFmpeg backend. `set(POS_FRAMES, n)`
// jumps to the keyframe before frame n-16 (counting frames as time x fps) and
// decodes forward to its estimate of n-1 (without colour conversion); the frame
// grabbed next is then recognised by its raw timestamp in the FrameIndex, which
// makes the result exact also for variable frame rate, where OpenCV's count is
// only an estimate. A thread started at open fills the FrameIndex from the
// demuxed packets (every frame's timestamp and the keyframes, no decoding), so
// that a seek anywhere needs no decoding of what lies before its keyframe.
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
    // Started last: nothing after it may throw (a joinable thread must be joined).
    packet_thread_ = std::thread([this] { BuildPacketIndex(); });
  }

  ~VideoFileSource() override {
    stop_packets_ = true;
    packet_thread_.join();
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
    // Demuxing is far faster than decoding up to an unindexed target.
    if (index >= index_->Size() && index - next_index_ > WalkLimit()) WaitForPackets({});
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
    if (WaitForPackets(progress)) {
      const int64_t frames = index_->Size();
      progress.Update("index frames", frames, frames);
      return frames;
    }
    // No usable packet timestamps: learn them by decoding.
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
    const double raw_ms = capture_.get(cv::CAP_PROP_POS_MSEC);
    // A frame drained from the decoder at the end reports no time of its own:
    // the packets give its true one (and make it the same in every read).
    if (next_index_ >= index_->Size() && index_->WouldExtrapolate(raw_ms)) WaitForPackets({});
    frame->t_s = index_->Record(next_index_, raw_ms, mismatch);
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

  // Without known keyframes: how far ahead decoding forward beats a seek.
  int64_t WalkLimit() const { return std::max<int64_t>(16, std::llround(0.75 * info_.nominal_fps)); }

  // Leaves the capture at a frame <= target (next_index_), as close as cheaply
  // possible: decoding forward (grab only) when that decodes no more frames
  // than a seek would, otherwise a keyframe seek to the last indexed frame <= target.
  void PositionBefore(int64_t target) {
    int64_t anchor = std::min(target, index_->Size() - 1);
    if (anchor >= next_index_ && DecodingForwardIsCheaper(anchor)) return;
    if (!SeekAtOrBefore(anchor)) Reopen();
  }

  bool DecodingForwardIsCheaper(int64_t target) const {
    const int64_t forward = target - next_index_;
    std::optional<int64_t> key = index_->KeyframeAtOrBefore(target);
    if (!key) return forward <= WalkLimit();
    if (*key <= next_index_) return true;  // same GOP, ahead: a seek would decode from its keyframe or earlier
    // OpenCV's seek lands on the keyframe before target - kOpenCvSeekMargin.
    const int64_t landing = index_->KeyframeAtOrBefore(std::max<int64_t>(0, target - kOpenCvSeekMargin)).value_or(0);
    return forward <= target - landing;
  }

  // Runs on packet_thread_: fills the index from the demuxed packets.
  void BuildPacketIndex() {
    bool filled = false;
    try {
      Progress progress{{}, &stop_packets_};
      if (std::optional<PacketIndex> packets = ReadPacketIndex(path_, progress)) filled = index_->Fill(*packets);
    } catch (const std::exception&) {
      // Cancelled (the source is closing) or unreadable: decoding stays the authority.
    }
    std::lock_guard lock(packet_mutex_);
    packets_done_ = true;
    packets_filled_ = filled;
    packet_done_cv_.notify_all();
  }

  // Waits for packet_thread_; true when it filled the index. Honours
  // `progress` cancellation (throws Cancelled).
  bool WaitForPackets(const Progress& progress) {
    std::unique_lock lock(packet_mutex_);
    while (!packet_done_cv_.wait_for(lock, std::chrono::milliseconds(50), [&] { return packets_done_; }))
      if (progress.Cancelled()) {
        lock.unlock();
        progress.Update("index frames", index_->Size(), info_.frame_count_hint);
      }
    return packets_filled_;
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

  std::atomic<bool> stop_packets_{false};  // asks packet_thread_ to give up (destruction)
  std::mutex packet_mutex_;
  std::condition_variable packet_done_cv_;
  bool packets_done_ = false;    // packet_thread_ has finished
  bool packets_filled_ = false;  // ... and filled index_ from the packets
  std::thread packet_thread_;    // last: started once everything it uses exists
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
