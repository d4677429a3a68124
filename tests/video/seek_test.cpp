// Random access: after Seek(i), Next() must give exactly the frame (pixels and
// timestamp) that a sequential read gives as frame i, on real H.264 files with
// B-frames, long GOPs, variable frame rate, rotation tags and conversions.
#include <atomic>
#include <fstream>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "core/video/frame_source.h"
#include "core/video/prefetch_source.h"
#include "tests/test_support.h"
#include "tests/video/video_fixtures.h"

namespace egonav::video {
namespace {

using egonav::testing::TempDir;
using namespace egonav::video::testing;
namespace fs = std::filesystem;

std::vector<VideoFrame> ReadAll(FrameSource& source) {
  std::vector<VideoFrame> frames;
  while (auto f = source.Next()) frames.push_back(std::move(*f));
  return frames;
}

bool SamePixels(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

// Seeks to each target and checks the delivered frame and the one after it
// against the sequential read `ref`.
void ExpectSeeksMatch(FrameSource& source, const std::vector<VideoFrame>& ref, const std::vector<int64_t>& targets) {
  for (int64_t i : targets) {
    SCOPED_TRACE("seek to " + std::to_string(i));
    ASSERT_TRUE(source.Seek(i));
    auto f = source.Next();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->index, i);
    EXPECT_DOUBLE_EQ(f->t_s, ref[i].t_s);
    EXPECT_TRUE(SamePixels(f->image, ref[i].image));
    if (i + 1 < static_cast<int64_t>(ref.size())) {
      auto g = source.Next();
      ASSERT_TRUE(g);
      EXPECT_EQ(g->index, i + 1);
      EXPECT_DOUBLE_EQ(g->t_s, ref[i + 1].t_s);
      EXPECT_TRUE(SamePixels(g->image, ref[i + 1].image));
    }
  }
}

// First, last, the drained tail, near keyframes, forward and backward jumps,
// then random ones.
std::vector<int64_t> Targets(int64_t n, int gop, int random_count) {
  std::vector<int64_t> t = {n / 2, 0, n - 1, n - 2, n - 4, gop, gop - 1, gop + 1, 2 * gop + 3, 1, n / 3, n - 3};
  std::mt19937 rng(7);
  std::uniform_int_distribution<int64_t> pick(0, n - 1);
  for (int k = 0; k < random_count; ++k) t.push_back(pick(rng));
  std::erase_if(t, [n](int64_t i) { return i < 0 || i >= n; });
  return t;
}

// Seeks to Targets(ref.size(), gop, random_count) give the sequential frames
// `ref`, both on a fresh source (the index still growing) and after
// IndexFrames; returns the indexed source for further checks.
std::unique_ptr<FrameSource> ExpectSeeksExactWithAndWithoutIndex(const std::filesystem::path& video,
                                                                  const std::vector<VideoFrame>& ref, int gop,
                                                                  int random_count) {
  const auto frames = static_cast<int64_t>(ref.size());
  auto lazy = OpenFrameSource(video);
  ExpectSeeksMatch(*lazy, ref, Targets(frames, gop, random_count));
  auto indexed = OpenFrameSource(video);
  EXPECT_EQ(indexed->IndexFrames({}), frames);
  ExpectSeeksMatch(*indexed, ref, Targets(frames, gop, random_count));
  return indexed;
}

TEST(Seek, LongGopExactWithAndWithoutIndex) {
  TempDir tmp;
  MakeTestsrcVideo(tmp / "g250.mp4", 300, 30, 320, 240, "-g 250 -sc_threshold 0");
  auto ref = ReadAll(*OpenFrameSource(tmp / "g250.mp4"));
  ASSERT_EQ(ref.size(), 300u);
  auto indexed = ExpectSeeksExactWithAndWithoutIndex(tmp / "g250.mp4", ref, 250, 15);
  EXPECT_FALSE(indexed->Seek(300));
  EXPECT_FALSE(indexed->Next());
  EXPECT_FALSE(indexed->Seek(-1));
  ExpectSeeksMatch(*indexed, ref, {299, 7});
  EXPECT_EQ(indexed->EndWarning(), "");
}

// Every one of the 21 frames from a keyframe on, reached both by a keyframe
// seek (coming from elsewhere) and by decoding on within the GOP, with
// B-frames (x264's default pyramid has non-reference frames, which a seek
// does not decode) and in HEVC (open GOPs: leading frames dropped after a
// seek), from fixed keyframes in the middle of the file and at its start.
class SeekNearKeyframe : public ::testing::TestWithParam<std::string> {};

TEST_P(SeekNearKeyframe, EachOfTheFirst20FramesAfterAKeyframeIsExact) {
  TempDir tmp;
  const int gop = 40, frames = 170;
  MakeTestsrcVideo(tmp / "v.mp4", frames, 30, 320, 240, GetParam());
  auto ref = ReadAll(*OpenFrameSource(tmp / "v.mp4"));
  ASSERT_EQ(ref.size(), static_cast<size_t>(frames));
  auto source = OpenFrameSource(tmp / "v.mp4");
  EXPECT_EQ(source->IndexFrames({}), frames);
  for (int key : {0, gop, 3 * gop}) {
    std::vector<int64_t> from_elsewhere, forward;
    for (int d = 0; d <= 20; ++d) {
      from_elsewhere.insert(from_elsewhere.end(), {frames - 1, key + d});
      forward.push_back(key + d);
    }
    ExpectSeeksMatch(*source, ref, from_elsewhere);
    ExpectSeeksMatch(*source, ref, forward);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Codecs, SeekNearKeyframe,
    ::testing::Values("-c:v libx264 -bf 3 -g 40 -keyint_min 40 -sc_threshold 0",
                      "-c:v libx265 -x265-params log-level=error:keyint=40:min-keyint=40:scenecut=0:bframes=4"));

// A raw H.264 stream: its packets carry no timestamps (no packet index), so
// decoding is the authority, for seeks and for IndexFrames.
TEST(Seek, ElementaryStreamWithoutPacketTimestampsExact) {
  TempDir tmp;
  MakeTestsrcVideo(tmp / "v.h264", 120, 30, 160, 120, "-g 30");
  auto ref = ReadAll(*OpenFrameSource(tmp / "v.h264"));
  ASSERT_EQ(ref.size(), 120u);
  ExpectSeeksExactWithAndWithoutIndex(tmp / "v.h264", ref, 30, 10);
}

TEST(Seek, PastTheEndWithoutIndexReturnsFalse) {
  TempDir tmp;
  MakeTestsrcVideo(tmp / "v.mp4", 50, 25, 160, 120, "-g 12");
  auto ref = ReadAll(*OpenFrameSource(tmp / "v.mp4"));
  auto source = OpenFrameSource(tmp / "v.mp4");
  EXPECT_FALSE(source->Seek(50));
  EXPECT_FALSE(source->Next());
  EXPECT_EQ(source->EndWarning(), "");
  ExpectSeeksMatch(*source, ref, {49, 30, 0});
  EXPECT_FALSE(source->Seek(1000));
}

TEST(Seek, VariableFrameRateExact) {
  TempDir tmp;
  // 30 fps, then 10 fps, then 60 fps: a frame count from time x fps runs
  // behind and ahead of the true frame number in different parts.
  // Integer pts in the 1/60 s time base of testsrc2 at 60 fps.
  MakeTestsrcVideo(tmp / "vfr.mp4", 150, 60, 320, 240,
                   "-vf \"setpts='if(lt(N,40),2*N,if(lt(N,80),80+6*(N-40),320+N-80))'\" -fps_mode passthrough -g 25");
  auto ref = ReadAll(*OpenFrameSource(tmp / "vfr.mp4"));
  ASSERT_EQ(ref.size(), 150u);
  ASSERT_NEAR(ref[60].t_s - ref[59].t_s, 0.1, 1e-6);
  ASSERT_NEAR(ref[100].t_s - ref[99].t_s, 1 / 60.0, 1e-6);
  auto source = OpenFrameSource(tmp / "vfr.mp4");
  ExpectSeeksMatch(*source, ref, Targets(150, 25, 25));
  // Reading on to the end after seeks into each part delivers every frame.
  for (int64_t start : {100, 60, 20, 130}) {
    SCOPED_TRACE("read on from " + std::to_string(start));
    ASSERT_TRUE(source->Seek(start));
    auto rest = ReadAll(*source);
    ASSERT_EQ(rest.size(), ref.size() - start);
    for (size_t k = 0; k < rest.size(); ++k) {
      EXPECT_DOUBLE_EQ(rest[k].t_s, ref[start + k].t_s);
      EXPECT_TRUE(SamePixels(rest[k].image, ref[start + k].image)) << "frame " << start + k;
    }
    EXPECT_EQ(source->EndWarning(), "");
  }
}

TEST(Seek, RotatedResizedGreyAsInSequentialReading) {
  TempDir tmp;
  MakeTestsrcVideo(tmp / "base.mp4", 120, 30, 320, 240, "-g 30");
  ASSERT_EQ(RunShell("ffmpeg -y -i '" + (tmp / "base.mp4").string() + "' -c copy -metadata:s:v:0 rotate=90 '" +
                     (tmp / "rot.mp4").string() + "'"), 0);
  VideoReadOptions options{.resize_width_px = 120, .grayscale = true};
  auto ref = ReadAll(*OpenFrameSource(tmp / "rot.mp4", options));
  ASSERT_EQ(ref.size(), 120u);
  ASSERT_EQ(ref[0].image.size(), cv::Size(120, 160));
  ASSERT_EQ(ref[0].image.type(), CV_8UC1);
  auto source = OpenFrameSource(tmp / "rot.mp4", options);
  EXPECT_EQ(source->Info().rotation_deg, 270);
  ExpectSeeksMatch(*source, ref, Targets(120, 30, 10));
  // Colour, native size, through the prefetching wrapper.
  auto colour_ref = ReadAll(*OpenFrameSource(tmp / "rot.mp4"));
  auto prefetching = PrefetchingSource::Wrap(OpenFrameSource(tmp / "rot.mp4"), 3);
  EXPECT_EQ(prefetching->IndexFrames({}), 120);
  ExpectSeeksMatch(*prefetching, colour_ref, Targets(120, 30, 10));
}

TEST(Seek, IndexingOnAnotherThreadWhileSeeking) {
  TempDir tmp;
  MakeTestsrcVideo(tmp / "v.mp4", 400, 30, 160, 120, "-g 30");
  auto ref = ReadAll(*OpenFrameSource(tmp / "v.mp4"));
  ASSERT_EQ(ref.size(), 400u);
  auto source = OpenFrameSource(tmp / "v.mp4");
  int64_t count = -2;
  std::thread indexer([&] { count = source->IndexFrames({}); });
  ExpectSeeksMatch(*source, ref, Targets(400, 30, 20));
  indexer.join();
  EXPECT_EQ(count, 400);
  ExpectSeeksMatch(*source, ref, Targets(400, 30, 10));
}

TEST(Seek, IndexingHonoursCancellation) {
  TempDir tmp;
  MakeTestsrcVideo(tmp / "v.mp4", 200, 30, 160, 120, "-g 30");
  auto ref = ReadAll(*OpenFrameSource(tmp / "v.mp4"));
  auto source = OpenFrameSource(tmp / "v.mp4");
  std::atomic<bool> cancel{true};
  int64_t reported = 0;
  Progress progress{[&](std::string_view, int64_t done, int64_t) { reported = done; }, &cancel};
  EXPECT_THROW(source->IndexFrames(progress), Cancelled);
  EXPECT_GT(reported, 0);
  ExpectSeeksMatch(*source, ref, {150, 10});
  cancel = false;
  EXPECT_EQ(source->IndexFrames(progress), 200);
}

TEST(Seek, TruncatedFileSeekPastItsEndWarns) {
  TempDir tmp;
  MakeTestsrcVideo(tmp / "full.mp4", 120, 30, 160, 120, "-g 15 -movflags +faststart");
  std::string bytes;
  {
    std::ifstream in(tmp / "full.mp4", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  {
    std::ofstream out(tmp / "half.mp4", std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  auto ref = ReadAll(*OpenFrameSource(tmp / "half.mp4"));
  ASSERT_GT(ref.size(), 10u);
  ASSERT_LT(ref.size(), 100u);
  auto source = OpenFrameSource(tmp / "half.mp4");
  EXPECT_FALSE(source->Seek(110));
  EXPECT_NE(source->EndWarning().find("truncated"), std::string::npos) << source->EndWarning();
  auto n = static_cast<int64_t>(ref.size());
  ExpectSeeksMatch(*source, ref, {n - 1, n / 2, 0});
}

}  // namespace
}  // namespace egonav::video
