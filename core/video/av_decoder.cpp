#include "core/video/av_decoder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <string_view>
#include <thread>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/display.h>
#include <libswscale/swscale.h>
}

#include "core/util/error.h"

namespace egonav::video::detail {
namespace {

// Receive errors in a row tolerated before the stream counts as ended
// (OpenCV 4.6's OPENCV_FFMPEG_DECODE_ATTEMPTS default).
constexpr int kMaxDecodeErrors = 64;

// FFmpeg logs every concealed macroblock at its default level; OpenCV set
// AV_LOG_ERROR for the whole process, which is what users of egonav saw.
// An application that chose a level itself keeps it.
void QuietFfmpegLog() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_ERROR);
  });
}

// Frame threads, one per core (at most 16, FFmpeg's advice), as OpenCV sets them.
int DecoderThreads() { return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 16u)); }

std::string FourCc(uint32_t tag) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    char c = static_cast<char>((tag >> (8 * i)) & 0xff);
    if (c >= 32 && c < 127) s += c;
  }
  return s;
}

}  // namespace

AvDecoder::AvDecoder(const std::filesystem::path& path)
    : path_(path), skip_before_pts_(std::numeric_limits<int64_t>::min()) {
  QuietFfmpegLog();
  input_ = OpenVideoInput(path_);
  if (!input_.format)
    throw Error("video", path_.string(), "is not a video FFmpeg can decode (corrupt or unsupported format)");
  if (!input_.stream) throw Error("video", path_.string(), "holds no video stream");
  const AVCodecParameters* par = input_.stream->codecpar;
  const AVCodec* codec = avcodec_find_decoder(par->codec_id);
  if (!codec)
    throw Error("video", path_.string(), std::string("has no decoder here for its ") +
                                             avcodec_get_name(par->codec_id) + " video");
  codec_.reset(avcodec_alloc_context3(codec));
  packet_.reset(av_packet_alloc());
  frame_.reset(av_frame_alloc());
  if (!codec_ || !packet_ || !frame_) throw Error("video", path_.string(), "out of memory opening the decoder");
  if (avcodec_parameters_to_context(codec_.get(), par) < 0)
    throw Error("video", path_.string(), "has video stream parameters FFmpeg rejects");
  codec_->thread_count = DecoderThreads();
  codec_->pkt_timebase = input_.stream->time_base;
  if (avcodec_open2(codec_.get(), codec, nullptr) < 0)
    throw Error("video", path_.string(), std::string("cannot open a ") + codec->name + " decoder for its video");
}

AvDecoder::~AvDecoder() = default;

int AvDecoder::Width() const { return input_.stream->codecpar->width; }
int AvDecoder::Height() const { return input_.stream->codecpar->height; }

double AvDecoder::NominalFps() const {
  return av_q2d(av_guess_frame_rate(input_.format.get(), input_.stream, nullptr));
}

int64_t AvDecoder::FrameCountHint() const {
  AVStream* stream = input_.stream;
  if (stream->nb_frames > 0) {
    // An MP4/MOV edit list (a stream-copied trim, `ffmpeg -ss 1.5 -t 4 -c
    // copy`) hides the frames before its cut from decoding, but nb_frames
    // counts them: 272 announced, 242 decoded, and a false "truncated"
    // warning. The demuxer flags those samples in its index (also in a
    // variable-rate file, where no duration times a rate counts them).
    const int entries = avformat_index_get_entries_count(stream);
    const bool quicktime = std::string_view(input_.format->iformat->name).starts_with("mov,");
    if (quicktime && entries > 0) {
      int64_t kept = 0;
      for (int i = 0; i < entries; ++i) kept += !(avformat_index_get_entry(stream, i)->flags & AVINDEX_DISCARD_FRAME);
      if (kept > 0) return std::min<int64_t>(stream->nb_frames, kept);
    }
    return stream->nb_frames;
  }
  // As OpenCV: container duration, else stream duration, times the rate.
  double duration_s = static_cast<double>(input_.format->duration) / AV_TIME_BASE;
  if (!(duration_s > 0) && stream->duration != AV_NOPTS_VALUE)
    duration_s = static_cast<double>(stream->duration) * av_q2d(stream->time_base);
  const auto count = static_cast<int64_t>(std::floor(duration_s * NominalFps() + 0.5));
  return count > 0 ? count : -1;
}

std::string AvDecoder::Codec() const {
  std::string tag = FourCc(input_.stream->codecpar->codec_tag);
  return tag.empty() ? avcodec_get_name(input_.stream->codecpar->codec_id) : tag;
}

double AvDecoder::DisplayRotationDeg() const {
  const uint8_t* matrix = av_stream_get_side_data(input_.stream, AV_PKT_DATA_DISPLAYMATRIX, nullptr);
  if (!matrix) return 0;
  const double deg = av_display_rotation_get(reinterpret_cast<const int32_t*>(matrix));
  return std::isfinite(deg) ? deg : 0;
}

bool AvDecoder::Decode() {
  for (;;) {
    const int received = avcodec_receive_frame(codec_.get(), frame_.get());
    if (received == 0) {
      decode_errors_ = 0;
      return true;
    }
    if (received == AVERROR_EOF) return false;
    if (received != AVERROR(EAGAIN) && ++decode_errors_ > kMaxDecodeErrors) return false;
    if (!SendNextPacket()) return false;
  }
}

// Feeds the decoder the next packet of the stream; at the end of the file the
// end-of-stream flush instead, so that the frames the decoder still holds
// come out. False once that was sent, and at damage: a read error, a packet
// the demuxer could read only in part (a truncated file) or one the decoder
// rejects. As with OpenCV the stream then ends without the frames the decoder
// holds: those may come after the damaged frame, which frame threads drop
// without a word, and would get the wrong frame numbers.
bool AvDecoder::SendNextPacket() {
  if (draining_) return false;
  for (;;) {
    av_packet_unref(packet_.get());
    const int read = av_read_frame(input_.format.get(), packet_.get());
    if (read == AVERROR_EOF) break;
    if (read < 0) return false;
    if (packet_->stream_index != input_.stream_index) continue;
    if (packet_->flags & AV_PKT_FLAG_CORRUPT) return false;
    const bool skippable = packet_->pts != AV_NOPTS_VALUE && packet_->pts < skip_before_pts_;
    // Read per packet, also by the frame threads (FFmpeg copies it when it submits the packet).
    codec_->skip_frame = keyframes_only_ ? AVDISCARD_NONKEY : skippable ? AVDISCARD_NONREF : AVDISCARD_DEFAULT;
    return avcodec_send_packet(codec_.get(), packet_.get()) >= 0;
  }
  draining_ = true;
  avcodec_send_packet(codec_.get(), nullptr);
  return true;
}

double AvDecoder::FrameMs() const {
  int64_t pts = frame_->pts != AV_NOPTS_VALUE ? frame_->pts : frame_->best_effort_timestamp;
  return pts == AV_NOPTS_VALUE ? 0.0 : StreamTimeMs(*input_.stream, pts);
}

// The same pixels as OpenCV 4.6 gave, which converted a whole coded frame (a
// multiple of the macroblock size): an even height, so that odd ones take the
// same converter (libswscale's fast one needs an even height), and rows of
// whole 32-pixel blocks (its SIMD code writes whole blocks and leaves a row's
// last pixels alone when the stride has no room for them), then the visible
// part. Unlike OpenCV's partial slice of a coded frame, the converted frame
// is whole, so that libswscale's generic path (10-bit H.264, say) also
// writes every row.
void AvDecoder::ConvertToBgr(cv::Mat& out) {
  const int width = frame_->width, height = frame_->height;
  const int even_height = height + (height & 1);
  sws_.reset(sws_getCachedContext(sws_.release(), width, even_height, static_cast<AVPixelFormat>(frame_->format),
                                  width, even_height, AV_PIX_FMT_BGR24, SWS_BICUBIC, nullptr, nullptr, nullptr));
  if (!sws_) throw Error("video", path_.string(), "has a pixel format libswscale cannot convert");
  RunConverter(sws_.get(), out, cv::Size(width, height), even_height);
}

// Whole 32-pixel blocks per row (libswscale's SIMD code writes them) and
// `converted_rows` rows; common sizes (1920x1080, 1280x720, 640x360) convert
// straight into `out`, others into padded_ and are cut to `visible`.
void AvDecoder::RunConverter(SwsContext* sws, cv::Mat& out, cv::Size visible, int converted_rows) {
  const int padded_width = (visible.width + 31) / 32 * 32;
  const bool direct = padded_width == visible.width && converted_rows == visible.height;
  cv::Mat& target = direct ? out : padded_;
  target.create(converted_rows, padded_width, CV_8UC3);
  uint8_t* planes[4] = {target.data, nullptr, nullptr, nullptr};
  int strides[4] = {static_cast<int>(target.step[0]), 0, 0, 0};
  sws_scale(sws, frame_->data, frame_->linesize, 0, frame_->height, planes, strides);
  if (!direct) target(cv::Rect(0, 0, visible.width, visible.height)).copyTo(out);
}

int AvDecoder::FrameWidth() const { return frame_->width; }
int AvDecoder::FrameHeight() const { return frame_->height; }

void AvDecoder::ConvertScaledToBgr(cv::Mat& out, cv::Size size) {
  scaled_sws_.reset(sws_getCachedContext(scaled_sws_.release(), frame_->width, frame_->height,
                                         static_cast<AVPixelFormat>(frame_->format), size.width, size.height,
                                         AV_PIX_FMT_BGR24, SWS_AREA, nullptr, nullptr, nullptr));
  if (!scaled_sws_) throw Error("video", path_.string(), "has a pixel format libswscale cannot convert");
  RunConverter(scaled_sws_.get(), out, size, size.height);
}

bool AvDecoder::SeekBackward(double ms) {
  const int64_t ts = StreamTimestamp(*input_.stream, ms);
  if (av_seek_frame(input_.format.get(), input_.stream_index, ts, AVSEEK_FLAG_BACKWARD) < 0) return false;
  avcodec_flush_buffers(codec_.get());
  draining_ = false;
  return true;
}

void AvDecoder::SkipDeblocking(bool skip) {
  // Read per packet, by the frame threads too (as skip_frame).
  codec_->skip_loop_filter = skip ? AVDISCARD_ALL : AVDISCARD_DEFAULT;
}

void AvDecoder::SkipNonReferenceBefore(double ms) {
  skip_before_pts_ = std::isfinite(ms) ? StreamTimestamp(*input_.stream, ms) : std::numeric_limits<int64_t>::min();
}

}  // namespace egonav::video::detail
