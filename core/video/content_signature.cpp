#include "core/video/content_signature.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "core/video/frame_source.h"

namespace egonav::video {

std::vector<uint8_t> ContentThumbnail(const cv::Mat& image, int width, int height) {
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else grey = image;
  cv::Mat small;
  cv::resize(grey, small, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  if (!small.isContinuous()) small = small.clone();
  return std::vector<uint8_t>(small.data, small.data + small.total());
}

void ContentSignatureBuilder::Offer(int64_t frame, const cv::Mat& image) {
  if (image.empty() || frame % stride_ != 0) return;
  if (signature_.width == 0) {
    signature_.width = kThumbnailWidth;
    signature_.height = std::max(1, static_cast<int>(std::lround(kThumbnailWidth * double(image.rows) / image.cols)));
  }
  signature_.samples.push_back({frame, ContentThumbnail(image, signature_.width, signature_.height)});
  if (signature_.samples.size() <= kMaxSamples) return;
  stride_ *= 2;  // keep the frames on the new stride: every other one
  std::vector<ContentSample> kept;
  for (ContentSample& s : signature_.samples)
    if (s.frame % stride_ == 0) kept.push_back(std::move(s));
  signature_.samples = std::move(kept);
}

namespace {
double Mean(const std::vector<uint8_t>& v) {
  double sum = 0;
  for (const uint8_t x : v) sum += x;
  return v.empty() ? 0 : sum / static_cast<double>(v.size());
}

// Mean absolute difference of the two thumbnails, their means taken out.
double PictureDifference(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  if (a.empty() || a.size() != b.size()) return 255;
  const double shift = Mean(a) - Mean(b);
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += std::abs(a[i] - b[i] - shift);
  return sum / static_cast<double>(a.size());
}
}  // namespace

ContentMatch CompareContent(const ContentSignature& signature, FrameSource& source, int max_samples,
                            const std::function<void(int, int)>& on_sample) {
  ContentMatch match;
  const size_t n = signature.samples.size();
  if (n == 0 || max_samples < 1) return match;
  const int picks = static_cast<int>(std::min(n, static_cast<size_t>(max_samples)));
  for (int i = 0; i < picks; ++i) {
    const size_t at = picks == 1 ? 0 : static_cast<size_t>(i) * (n - 1) / (picks - 1);
    const ContentSample& sample = signature.samples[at];
    // The frames around the sample, decoded in one run after one seek.
    const int64_t first = std::max<int64_t>(0, sample.frame - kOffsetSearchFrames);
    std::vector<std::pair<int, double>> by_offset;  // offset from the sample's frame, difference
    if (source.Seek(first))
      while (auto frame = source.Next()) {
        if (frame->index > sample.frame + kOffsetSearchFrames) break;
        by_offset.emplace_back(static_cast<int>(frame->index - sample.frame),
                               PictureDifference(sample.grey, ContentThumbnail(frame->image, signature.width,
                                                                               signature.height)));
      }
    const auto same = std::find_if(by_offset.begin(), by_offset.end(), [](const auto& o) { return o.first == 0; });
    if (same == by_offset.end()) {
      match.missing_frame = sample.frame;
      return match;
    }
    ++match.compared;
    if (same->second > match.worst_difference || match.worst_frame < 0) {
      match.worst_difference = same->second;
      match.worst_frame = sample.frame;
    }
    // Another frame clearly closer than the sample's own (on a still picture
    // every neighbour is as close, and none is taken for an offset).
    const auto best = std::min_element(by_offset.begin(), by_offset.end(),
                                       [](const auto& a, const auto& b) { return a.second < b.second; });
    if (best->first != 0 && best->second < 0.5 * same->second && same->second > 1.0 && match.offset_frames == 0) {
      match.offset_frames = best->first;
      match.offset_frame = sample.frame;
    }
    if (on_sample) on_sample(i + 1, picks);
  }
  return match;
}

std::string GreyToHex(const std::vector<uint8_t>& grey) {
  static const char* kDigits = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * grey.size());
  for (const uint8_t v : grey) {
    hex += kDigits[v >> 4];
    hex += kDigits[v & 15];
  }
  return hex;
}

std::vector<uint8_t> GreyFromHex(const std::string& hex) {
  auto digit = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    throw std::invalid_argument("not a hex digit");
  };
  if (hex.size() % 2 != 0) throw std::invalid_argument("odd number of hex digits");
  std::vector<uint8_t> grey(hex.size() / 2);
  for (size_t i = 0; i < grey.size(); ++i) grey[i] = static_cast<uint8_t>(16 * digit(hex[2 * i]) + digit(hex[2 * i + 1]));
  return grey;
}

}  // namespace egonav::video
