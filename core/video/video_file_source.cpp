#include "core/video/video_file_source.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "core/util/error.h"
#include "core/video/av_decoder.h"
#include "core/video/frame_convert.h"
#include "core/video/frame_index.h"
#include "core/video/packet_index.h"

namespace egonav::video::detail {
namespace {

// Fewer decoded frames than this fraction of the container's count means the
// file was cut short (containers round their count; a few frames of slack).
constexpr double kTruncatedFraction = 0.95;

// Seek attempts (each one decodes a frame) before falling back to decoding
// from the start.
constexpr int kSeekAttempts = 6;

// Random access on an AvDecoder. Seek(i) seeks the demuxer to the keyframe at
// or before frame i and decodes forward, colour-converting frame i only; the
// frames met on the way are recognised by their timestamps in the
// FrameIndex, which makes the result exact also for variable frame rate. A
// thread started at open fills the FrameIndex from the demuxed packets (every
// frame's timestamp and the keyframes, no decoding), so that a seek anywhere
// needs no decoding of what lies before its keyframe, and the non-reference
// frames before the target need no decoding at all.
class VideoFileSource : public FrameSource {
 public:
  VideoFileSource(std::filesystem::path path, const VideoReadOptions& options)
      : path_(std::move(path)), options_(options) {
    Open();
    info_.path = path_.string();
    info_.is_image_folder = false;
    info_.nominal_fps = decoder_->NominalFps();
    info_.frame_count_hint = decoder_->FrameCountHint();
    rotation_deg_ = ClockwiseRotationForMeta(decoder_->DisplayRotationDeg());
    info_.rotation_deg = rotation_deg_;
    info_.codec = decoder_->Codec();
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
    // Packets sent from here on skip what no frame from the target on needs.
    const std::optional<double> target_ms = KnownTime(index);
    decoder_->SkipNonReferenceBefore(target_ms.value_or(-std::numeric_limits<double>::infinity()));
    PositionBefore(index);
    VideoFrame frame;
    bool on_track = (!target_ms || SkipTo(index, *target_ms)) && DecodeUpTo(index, &frame, true);
    if (!on_track) {
      // The frames met on the way disagree with the index, or the stream
      // ended before the target: decode from frame 0 (slow, but exact).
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
    // No usable packet timestamps: learn them by decoding (no colour
    // conversion), with a decoder of its own so that the caller's thread can
    // go on reading.
    AvDecoder decoder(path_);
    int64_t total = info_.frame_count_hint;
    int64_t frames = 0;
    while (decoder.Decode()) {
      index_->Record(frames, decoder.FrameMs());
      if (++frames % 64 == 0) progress.Update("index frames", frames, total);
    }
    index_->MarkComplete(frames);
    progress.Update("index frames", frames, frames);
    return index_->CompleteCount().value_or(frames);
  }

  std::string EndWarning() const override { return warning_; }
  int64_t FramesDecoded() const override { return frames_decoded_; }

 private:
  // Opens (or reopens) the decoder at frame 0.
  void Open() {
    decoder_ = std::make_unique<AvDecoder>(path_);
    decoder_->SkipDeblocking(options_.skip_deblocking);
    raw_size_ = {decoder_->Width(), decoder_->Height()};
    next_index_ = 0;
    held_ = false;
  }

  // One frame from the decoder, counted (FramesDecoded).
  bool DecodeNext() {
    if (!decoder_->Decode()) return false;
    ++frames_decoded_;
    return true;
  }

  void Reopen() {
    Open();
    delivered_ = DeliveredSize(raw_size_.width, raw_size_.height, rotation_deg_, options_.resize_width_px);
  }

  // Decodes frame next_index_ (converted to the delivered image if
  // `retrieve`), records it in the index and advances.
  bool Step(bool retrieve, VideoFrame* frame, bool* mismatch) {
    if (!held_ && !DecodeNext()) return false;
    held_ = false;
    if (retrieve) frame->image = DeliveredImage();
    frame->t_s = index_->Record(next_index_, decoder_->FrameMs(), mismatch);
    frame->index = next_index_++;
    max_decoded_ = std::max(max_decoded_, next_index_);
    return true;
  }

  // The decoder's current frame, colour-converted, resized and rotated.
  cv::Mat DeliveredImage() {
    if (options_.scale_while_converting && !options_.grayscale && options_.resize_width_px > 0) {
      const cv::Size delivered =
          DeliveredSize(decoder_->FrameWidth(), decoder_->FrameHeight(), rotation_deg_, options_.resize_width_px);
      const cv::Size before_rotation = SizeBeforeRotation(delivered, rotation_deg_);
      if (before_rotation.width < decoder_->FrameWidth()) {
        cv::Mat scaled;
        decoder_->ConvertScaledToBgr(scaled, before_rotation);
        return rotation_deg_ == 0 ? scaled : ConvertFrame(scaled, rotation_deg_, delivered, options_);
      }
    }
    decoder_->ConvertToBgr(raw_);
    if (raw_.size() != raw_size_) {
      raw_size_ = raw_.size();
      delivered_ = DeliveredSize(raw_size_.width, raw_size_.height, rotation_deg_, options_.resize_width_px);
    }
    if (rotation_deg_ != 0 || delivered_ != raw_size_ || options_.grayscale)
      return ConvertFrame(raw_, rotation_deg_, delivered_, options_);
    // Delivered as converted: hand the buffer out (the next frame gets a new one) rather than copy it.
    cv::Mat image = raw_;
    raw_.release();
    return image;
  }

  // Decodes forward from next_index_ to frame `target` (converted, into
  // *frame). False only when `check` is set and a frame's timestamp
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

  // The timestamp of frame `index` where the packets gave every frame's.
  std::optional<double> KnownTime(int64_t index) const {
    if (!index_->HasPackets()) return std::nullopt;
    std::optional<FrameIndex::Entry> entry = index_->At(index);
    return entry ? std::optional<double>(entry->raw_ms) : std::nullopt;
  }

  // Decodes, without conversion or recording (the packets indexed these
  // frames), until the decoder holds frame `target` (held_), recognised by
  // its time `target_ms`. False when the stream ends first or a later frame
  // comes out instead. Both sides compute times with one formula from the
  // same integers, so they compare exactly.
  bool SkipTo(int64_t target, double target_ms) {
    for (;;) {
      if (!held_ && !DecodeNext()) return false;
      held_ = false;
      const double ms = decoder_->FrameMs();
      if (ms < target_ms) continue;
      if (ms != target_ms) return false;
      next_index_ = target;
      held_ = true;
      return true;
    }
  }

  // Without known keyframes: how far ahead decoding forward beats a seek.
  int64_t WalkLimit() const { return std::max<int64_t>(16, std::llround(0.75 * info_.nominal_fps)); }

  // Leaves the decoder at a frame <= target (next_index_), as close as
  // cheaply possible: decoding forward when that decodes no more frames than
  // a seek would, otherwise a keyframe seek for the last indexed frame <= target.
  void PositionBefore(int64_t target) {
    int64_t anchor = std::min(target, index_->Size() - 1);
    if (anchor >= next_index_ && DecodingForwardIsCheaper(anchor)) return;
    if (!SeekAtOrBefore(anchor)) Reopen();
  }

  bool DecodingForwardIsCheaper(int64_t target) const {
    std::optional<int64_t> key = index_->KeyframeAtOrBefore(target);
    if (!key) return target - next_index_ <= WalkLimit();
    // A seek decodes from the target's keyframe: ahead within its GOP, decoding on decodes less.
    return *key <= next_index_;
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

  // Seeks so that the decoder holds an identified frame <= target (held_):
  // the target's keyframe where the keyframes are known, otherwise the
  // keyframe the demuxer finds before the target's time (its index may be
  // by decode time, so with B-frames that can be after the target: then aim
  // earlier). False when no landing can be identified (a demuxer that cannot
  // seek, frames without timestamps).
  bool SeekAtOrBefore(int64_t target) {
    int64_t aim = index_->KeyframeAtOrBefore(target).value_or(target);
    // Frames without a timestamp of their own cannot be aimed at.
    while (aim > 0 && !index_->At(aim).value_or(FrameIndex::Entry{}).matchable) --aim;
    int64_t step = 16;
    for (int attempt = 0; attempt < kSeekAttempts; ++attempt, aim = std::max<int64_t>(0, aim - step), step *= 2) {
      held_ = false;
      std::optional<FrameIndex::Entry> entry = index_->At(aim);
      if (!entry || !decoder_->SeekBackward(entry->raw_ms) || !DecodeNext()) return false;
      std::optional<int64_t> landed = index_->FindByRawMs(decoder_->FrameMs(), 0);
      if (landed && *landed <= target) {
        next_index_ = *landed;
        held_ = true;
        return true;
      }
      if (aim == 0) return false;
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
  std::unique_ptr<AvDecoder> decoder_;
  VideoInfo info_;  // fixed after construction (IndexFrames reads it from another thread)
  std::unique_ptr<FrameIndex> index_;
  int rotation_deg_ = 0;
  cv::Size raw_size_, delivered_;
  cv::Mat raw_;  // colour-converted frame before resizing and rotation
  VideoFrame pending_;
  bool has_pending_ = false;
  int64_t next_index_ = 0;  // true frame number of the next frame the decoder gives
  bool held_ = false;       // the decoder holds frame next_index_ already (decoded, not yet used)
  bool at_end_ = false;
  int64_t max_decoded_ = 0;
  int64_t frames_decoded_ = 0;  // by every decoder this source opened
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
