// Keyframe previews: each frame gets the picture of the true last keyframe at
// or before it (never an earlier one that happens to be decoded), scaled and
// rotated as the frame source delivers; cancellation and bad files.
#include <atomic>
#include <fstream>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "core/video/frame_source.h"
#include "core/video/keyframe_previews.h"
#include "tests/test_support.h"
#include "tests/video/video_fixtures.h"

namespace egonav::video {
namespace {

using egonav::testing::TempDir;
using namespace egonav::video::testing;
namespace fs = std::filesystem;

TEST(KeyframePreviews, EachFrameGetsTheLastKeyframeAtOrBeforeIt) {
  TempDir tmp;
  const fs::path video = tmp / "indexed.mp4";
  MakeVideo(video, 50, 60.0, "-bf 3 -sc_threshold 0");  // a keyframe every 10 frames, B-frames between
  KeyframePreviews previews;
  EXPECT_EQ(DecodeKeyframePreviews(video, 0, previews, {}), 5);
  EXPECT_EQ(previews.KeyframeCount(), 5u);
  EXPECT_EQ(previews.DecodedCount(), 5u);
  EXPECT_GT(previews.Bytes(), 5u * 1000);
  for (int k = 0; k < 50; ++k) {
    std::optional<KeyframePreview> p = previews.AtOrBefore(k);
    ASSERT_TRUE(p) << "frame " << k;
    EXPECT_EQ(p->frame_index, k / 10 * 10) << "frame " << k;
    ASSERT_EQ(p->image.size(), cv::Size(kWidth, kHeight));
    EXPECT_EQ(DecodeIndex(p->image), p->frame_index) << "the picture is the keyframe's";
  }
  EXPECT_FALSE(previews.AtOrBefore(-1));
}

TEST(KeyframePreviews, AnUndecodedKeyframeIsNotStoodInForByAnEarlierOne) {
  KeyframePreviews previews;
  EXPECT_FALSE(previews.AtOrBefore(0)) << "nothing known yet";
  previews.SetKeyframes({20, 0, 10});
  previews.Add(0, cv::Mat(8, 8, CV_8UC3, cv::Scalar(0, 0, 255)));
  ASSERT_TRUE(previews.AtOrBefore(9));
  EXPECT_EQ(previews.AtOrBefore(9)->frame_index, 0);
  EXPECT_FALSE(previews.AtOrBefore(15)) << "keyframe 10 is the one to show, and it is not decoded";
  EXPECT_FALSE(previews.KeyframeAtOrBefore(15));
  EXPECT_EQ(previews.KeyframeAtOrBefore(9), 0);
  previews.Add(20, cv::Mat(8, 8, CV_8UC3, cv::Scalar(255, 0, 0)));
  ASSERT_TRUE(previews.AtOrBefore(99));
  EXPECT_EQ(previews.AtOrBefore(99)->frame_index, 20);
  const cv::Mat blue = previews.AtOrBefore(99)->image;
  EXPECT_GT(blue.at<cv::Vec3b>(4, 4)[0], 200) << "JPEG round trip keeps the picture";
}

TEST(KeyframePreviews, ScaledAndRotatedAsTheFrameSourceDeliversThem) {
  TempDir tmp;
  MakeTestsrcVideo(tmp / "v.mp4", 30, 30, 320, 240, "-g 15 -sc_threshold 0");
  ASSERT_EQ(RunShell("ffmpeg -y -loglevel error -i '" + (tmp / "v.mp4").string() +
                     "' -c copy -metadata:s:v:0 rotate=90 '" + (tmp / "rotated.mp4").string() + "'"),
            0);
  for (const char* name : {"v.mp4", "rotated.mp4"}) {
    SCOPED_TRACE(name);
    KeyframePreviews previews;
    EXPECT_EQ(DecodeKeyframePreviews(tmp / name, 160, previews, {}), 2);
    auto source = OpenFrameSource(tmp / name, {.resize_width_px = 160, .scale_while_converting = true});
    for (int64_t key : {0, 15}) {
      ASSERT_TRUE(source->Seek(key));
      const cv::Mat expected = source->Next()->image;
      ASSERT_TRUE(source->Seek(key + 7));
      const cv::Mat later = source->Next()->image;
      const std::optional<KeyframePreview> p = previews.AtOrBefore(key + 3);
      ASSERT_TRUE(p);
      EXPECT_EQ(p->frame_index, key);
      ASSERT_EQ(p->image.size(), expected.size());
      // The sharp test pattern loses some to JPEG, far less than to another frame.
      const double psnr = cv::PSNR(p->image, expected);
      EXPECT_GT(psnr, 20.0) << "keyframe " << key;
      EXPECT_GT(psnr, cv::PSNR(p->image, later) + 6.0) << "keyframe " << key;
    }
  }
}

TEST(KeyframePreviews, CancelledAndCorruptVideos) {
  TempDir tmp;
  MakeVideo(tmp / "v.mp4", 40, 30.0, "-sc_threshold 0");
  std::atomic<bool> cancel{true};
  KeyframePreviews previews;
  EXPECT_THROW(DecodeKeyframePreviews(tmp / "v.mp4", 0, previews, {{}, &cancel}), Cancelled);
  std::ofstream(tmp / "broken.mp4") << "not a video at all";
  try {
    DecodeKeyframePreviews(tmp / "broken.mp4", 0, previews, {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.mp4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace egonav::video
