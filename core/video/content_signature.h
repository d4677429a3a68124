// What a recording looks like, in a few hundred bytes: grey thumbnails (16 px
// wide) of frames spread over it, taken from the frames processing decoded.
// A remuxed or re-encoded copy of the recording gives nearly the same
// thumbnails; another recording of the same size and length (the same phone,
// the same room, another walk) does not. File fingerprints cannot tell a
// copy from another recording (the bytes of both differ), nor can the size
// and frame count alone.
//
//   ContentSignatureBuilder builder;
//   while (auto frame = source->Next()) builder.Offer(frame->index, frame->image);
//   session.source.content = builder.Finish();
//   ...
//   ContentMatch m = CompareContent(session.source.content, *OpenFrameSource(copy, same_read_options));
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace egonav::video {

class FrameSource;

struct ContentSample {
  int64_t frame = 0;           // source frame index
  std::vector<uint8_t> grey;   // width x height, row-major
  friend bool operator==(const ContentSample&, const ContentSample&) = default;
};

struct ContentSignature {
  int width = 0, height = 0;  // of each thumbnail; 0 = no signature (a session from before schema 5)
  std::vector<ContentSample> samples;  // ascending frames
  bool empty() const { return samples.empty(); }
  friend bool operator==(const ContentSignature&, const ContentSignature&) = default;
};

// The thumbnail of one frame (grey or BGR, any size): area-averaged to
// `width` x `height` grey pixels.
std::vector<uint8_t> ContentThumbnail(const cv::Mat& image, int width, int height);

// Collects thumbnails of frames spread evenly over a stream of unknown
// length: one every `stride` frames, the stride doubling (and every other
// sample dropped) whenever more than kMaxSamples are held, so a signature
// has between kMaxSamples / 2 and kMaxSamples samples whatever the length.
class ContentSignatureBuilder {
 public:
  static constexpr int kThumbnailWidth = 16;
  static constexpr size_t kMaxSamples = 32;
  static constexpr int64_t kFirstStride = 30;  // frames
  void Offer(int64_t frame, const cv::Mat& image);
  ContentSignature Finish() const { return signature_; }

 private:
  ContentSignature signature_;
  int64_t stride_ = kFirstStride;
};

// How a video's pictures compare with a signature. Differences are mean
// absolute grey differences, levels (0-255), of the thumbnails with their
// means taken out (a copy made brighter or darker is the same picture).
struct ContentMatch {
  int compared = 0;              // samples decoded and compared
  double worst_difference = 0;   // the largest difference of a sample with the same frame of the video
  int64_t worst_frame = -1;      // the frame it was at
  int64_t missing_frame = -1;    // a sampled frame the video does not have; -1 none
  // Where the video's frame k + offset matches the sample of frame k clearly
  // better than its frame k does (frames added or dropped before it: every
  // label would land on another frame); 0 none.
  int offset_frames = 0;
  int64_t offset_frame = -1;     // the sample it was found at
};

// Difference under which a sample counts as the same picture: a re-encode at
// a phone's or a web video's quality stays well under it (a crf-35 x264
// re-encode of a synthetic walk: under 3), another walk through the same
// room is tens of levels off.
inline constexpr double kSamePictureMaxDifference = 8.0;
// How far either side of each sample CompareContent looks for an offset.
inline constexpr int kOffsetSearchFrames = 2;

// Decodes up to `max_samples` of the signature's frames (spread over it:
// the first, the last and between), each with kOffsetSearchFrames either
// side, from `source`, which must deliver frames as processing read them
// (the session's VO width, grey), and compares them. `on_sample(done, total)`
// after each sample (a progress line; it may throw to cancel).
ContentMatch CompareContent(const ContentSignature& signature, FrameSource& source, int max_samples = 8,
                            const std::function<void(int, int)>& on_sample = {});

// Hex text of a thumbnail and back (the session JSON's form); throws
// std::invalid_argument on a malformed one.
std::string GreyToHex(const std::vector<uint8_t>& grey);
std::vector<uint8_t> GreyFromHex(const std::string& hex);

}  // namespace egonav::video
