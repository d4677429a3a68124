// The frame index built by demuxing packets (no decoding) against what the
// decoder reports, and seeks that rely on it.
#include <fstream>

#include <gtest/gtest.h>

#include "core/video/av_decoder.h"
#include "core/video/frame_source.h"
#include "core/video/packet_index.h"
#include "tests/test_support.h"
#include "tests/video/video_fixtures.h"

namespace egonav::video {
namespace {

using egonav::testing::TempDir;
using namespace egonav::video::testing;

// What the decoder reports for each decoded frame, in order.
std::vector<double> DecodedRawMs(const std::filesystem::path& path) {
  detail::AvDecoder decoder(path);
  std::vector<double> raw;
  while (decoder.Decode()) raw.push_back(decoder.FrameMs());
  return raw;
}

// Every frame, the ones drained from the decoder at the end included, has
// exactly the packets' time (a seek recognises frames by it).
void ExpectPacketsMatchDecoder(const std::filesystem::path& path, int frames) {
  auto packets = detail::ReadPacketIndex(path, {});
  ASSERT_TRUE(packets);
  std::vector<double> raw = DecodedRawMs(path);
  ASSERT_EQ(raw.size(), static_cast<size_t>(frames));
  ASSERT_EQ(packets->pts_ms.size(), raw.size());
  for (size_t k = 0; k < raw.size(); ++k) EXPECT_EQ(packets->pts_ms[k], raw[k]) << "frame " << k;
}

// pts (in 1/60 s) of the VFR fixture: 30 fps, then 10 fps, then 60 fps.
double VfrTime(int n) { return (n < 40 ? 2 * n : n < 80 ? 80 + 6 * (n - 40) : 320 + n - 80) / 60.0; }
const char* kVfrFilter =
    "-vf \"setpts='if(lt(N,40),2*N,if(lt(N,80),80+6*(N-40),320+N-80))'\" -fps_mode passthrough -g 25";

TEST(PacketIndex, VariableFrameRateEqualsDecodedTimestamps) {
  TempDir tmp;
  MakeTestsrcVideo(tmp / "vfr.mp4", 150, 60, 320, 240, kVfrFilter);
  ExpectPacketsMatchDecoder(tmp / "vfr.mp4", 150);
  // Delivered timestamps are the exact presentation times, the drained tail included.
  auto source = OpenFrameSource(tmp / "vfr.mp4");
  int n = 0;
  while (auto f = source->Next()) {
    EXPECT_NEAR(f->t_s, VfrTime(n), 1e-9) << "frame " << n;
    ++n;
  }
  EXPECT_EQ(n, 150);
}

TEST(PacketIndex, BFramesInPresentationOrderWithKeyframes) {
  TempDir tmp;
  // B-frames (x264 default 3), a keyframe every 25 frames exactly.
  MakeTestsrcVideo(tmp / "b.mp4", 130, 30, 320, 240, "-bf 3 -g 25 -keyint_min 25 -sc_threshold 0");
  ExpectPacketsMatchDecoder(tmp / "b.mp4", 130);
  auto packets = detail::ReadPacketIndex(tmp / "b.mp4", {});
  ASSERT_TRUE(packets);
  EXPECT_EQ(packets->keyframes, (std::vector<int64_t>{0, 25, 50, 75, 100, 125}));
  for (size_t k = 1; k < packets->pts_ms.size(); ++k)
    EXPECT_NEAR(packets->pts_ms[k] - packets->pts_ms[k - 1], 1000 / 30.0, 1e-6);
}

TEST(PacketIndex, NotAVideoGivesNothing) {
  TempDir tmp;
  {
    std::ofstream out(tmp / "x.mp4");
    out << "not a video";
  }
  EXPECT_FALSE(detail::ReadPacketIndex(tmp / "x.mp4", {}));
}

// A seek far ahead on a freshly opened source is exact and decodes from the
// target's keyframe, not from the start.
TEST(PacketIndex, SeekFarAheadOnUnindexedFileIsExactAndShort) {
  TempDir tmp;
  constexpr int kFrames = 2400, kGop = 60;
  MakeTestsrcVideo(tmp / "long.mp4", kFrames, 60, 160, 120, "-g 60");
  std::vector<VideoFrame> ref;
  auto reader = OpenFrameSource(tmp / "long.mp4");
  while (auto f = reader->Next()) ref.push_back(std::move(*f));
  ASSERT_EQ(ref.size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(reader->FramesDecoded(), kFrames);
  for (int64_t target : {2300, 2399, 1234}) {
    SCOPED_TRACE("seek to " + std::to_string(target));
    auto source = OpenFrameSource(tmp / "long.mp4");
    ASSERT_TRUE(source->Seek(target));
    auto f = source->Next();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->index, target);
    EXPECT_DOUBLE_EQ(f->t_s, ref[target].t_s);
    EXPECT_EQ(cv::norm(f->image, ref[target].image, cv::NORM_INF), 0);
    // The frame decoded at open, then at most the target's GOP up to the
    // target: not the thousands of frames before it.
    EXPECT_GE(source->FramesDecoded(), 2);
    EXPECT_LE(source->FramesDecoded(), 1 + target % kGop + 1);
  }
}

}  // namespace
}  // namespace egonav::video
