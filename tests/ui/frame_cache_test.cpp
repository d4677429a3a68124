// Frame cache over a real decoded video: right frames after seeks, decode-ahead.
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include <gtest/gtest.h>

#include "tests/test_support.h"
#include "tests/ui/video_fixture.h"
#include "ui/app/frame_cache.h"

namespace egonav::ui {
namespace {

TEST(FrameCache, DeliversTheRequestedFramesForwardBackwardAndAfterJumps) {
  egonav::testing::TempDir dir;
  const auto video = dir / "v.avi";
  testing::WriteTestVideo(video, 100);
  FrameCache cache(video, {.display_width_px = 320, .capacity_frames = 30, .ahead_frames = 10});
  for (int k : {0, 1, 2, 50, 10, 99, 3, 60}) {
    auto img = cache.Wait(k, 10.0);
    ASSERT_TRUE(img) << "frame " << k;
    EXPECT_EQ(testing::DecodeFrameIndex(*img), k % 60);
  }
  EXPECT_FALSE(cache.Wait(150, 5.0));  // past the end: no frame, no hang
}

TEST(FrameCache, DecodesAheadOfThePlayhead) {
  egonav::testing::TempDir dir;
  const auto video = dir / "v.avi";
  testing::WriteTestVideo(video, 60);
  FrameCache cache(video, {.display_width_px = 320, .capacity_frames = 40, .ahead_frames = 20});
  ASSERT_TRUE(cache.Wait(5, 10.0));
  // The worker keeps decoding frames 6..25 for the same target without being asked.
  for (int i = 0; i < 500 && cache.Stats().decoded < 21; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const auto before = cache.Stats();
  for (int k = 6; k <= 20; ++k) ASSERT_TRUE(cache.Get(k)) << k;  // all hits: no waiting
  EXPECT_EQ(cache.Stats().hits - before.hits, 15);
}

// Polls `done` for up to `timeout_s`; what the UI loop does when it is woken.
template <typename F>
bool Eventually(F&& done, double timeout_s = 10.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

TEST(FrameCache, WakesTheUiWhenTheAskedForFrameIsDecodedNotForFramesDecodedAhead) {
  egonav::testing::TempDir dir;
  const auto video = dir / "v.avi";
  testing::WriteTestVideo(video, 60);
  std::atomic<int> wakes{0};
  FrameCache cache(video, {.display_width_px = 320, .capacity_frames = 40, .ahead_frames = 20,
                           .on_ready = [&] { ++wakes; }});
  // It starts at frame 0, where a session opens, and wakes the UI once that
  // is decoded (the test had raced it: a wake before frame 10 was there).
  ASSERT_TRUE(Eventually([&] { return wakes == 1 && cache.Stats().decoded >= 21; }));
  EXPECT_FALSE(cache.Get(40));  // not decoded yet: the UI draws a placeholder and sleeps
  ASSERT_TRUE(Eventually([&] { return wakes == 2; }));
  ASSERT_TRUE(cache.Get(40));
  // Frames 41..59 are decoded ahead for the same request without waking the UI again.
  ASSERT_TRUE(Eventually([&] { return cache.Stats().decoded >= 21 + 20; }));
  EXPECT_EQ(wakes, 2);
}

// A cache over a 60-frame test video written into `dir`, whose decoding
// ahead waits `settle_ms` after each seek.
std::unique_ptr<FrameCache> SettlingCache(const egonav::testing::TempDir& dir, int settle_ms) {
  const auto video = dir / "v.avi";
  testing::WriteTestVideo(video, 60);
  return std::make_unique<FrameCache>(video, FrameCacheOptions{.display_width_px = 320, .capacity_frames = 40,
                                                               .ahead_frames = 20, .settle_after_seek_ms = settle_ms});
}

// Someone scrubbing asks for a new frame every UI frame: after a seek the
// worker waits for that next request instead of starting on the frames ahead
// (whose first decode the next seek would have to wait for), and playing ends
// the wait.
TEST(FrameCache, AfterASeekDecodesAheadOnlyOnceNoNewRequestCameOrWhenPlaying) {
  egonav::testing::TempDir dir;
  auto owned = SettlingCache(dir, 60000);
  FrameCache& cache = *owned;
  ASSERT_TRUE(cache.Wait(30, 10.0));
  const int64_t at_seek = cache.Stats().decoded;  // 1, or more if frame 0 was decoded before the request
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(cache.Stats().decoded, at_seek) << "decoded ahead while the next seek may be coming";
  // The next request ends the wait at once, not after the settle's minute.
  auto img = cache.Wait(45, 10.0);
  ASSERT_TRUE(img);
  EXPECT_EQ(testing::DecodeFrameIndex(*img), 45);
  EXPECT_EQ(cache.Stats().decoded, at_seek + 1);
  cache.SetPlaying(true);  // playing on from frame 45 wants 46, 47, ... now
  ASSERT_TRUE(Eventually([&] { return cache.Stats().decoded >= at_seek + 15; }));  // 46..59, the last frames
  for (int k = 46; k < 60; ++k) EXPECT_TRUE(cache.Get(k)) << k;
}

TEST(FrameCache, DecodesAheadAfterTheSettleWhenNoRequestComes) {
  egonav::testing::TempDir dir;
  auto cache = SettlingCache(dir, 50);
  ASSERT_TRUE(cache->Wait(30, 10.0));
  ASSERT_TRUE(Eventually([&] { return cache->Stats().decoded >= 21; }));  // 31..50 without being asked
}

// The scrub proxy's cache: while paused it decodes the frame asked for and
// nothing past it (the exact frame's decode needs the cores), and decodes
// ahead again as soon as playing starts.
TEST(FrameCache, WithoutDecodingAheadWhilePausedDecodesOnlyWhatIsAskedForUntilPlaying) {
  egonav::testing::TempDir dir;
  const auto video = dir / "v.avi";
  testing::WriteTestVideo(video, 60);
  FrameCache cache(video, {.display_width_px = 320, .capacity_frames = 40, .ahead_frames = 20,
                           .settle_after_seek_ms = 0, .decode_ahead_while_paused = false});
  ASSERT_TRUE(cache.Wait(30, 10.0));
  const int64_t at_seek = cache.Stats().decoded;  // 1, or 2 if frame 0 was decoded before the request
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(cache.Stats().decoded, at_seek) << "decoded ahead while paused";
  EXPECT_FALSE(cache.Get(31));
  ASSERT_TRUE(Eventually([&] { return cache.Get(31) != nullptr; }));  // asked for: decoded
  cache.SetPlaying(true);
  ASSERT_TRUE(Eventually([&] { return cache.Stats().decoded >= at_seek + 21; }));  // 32..51 without being asked
  for (int k = 32; k <= 51; ++k) EXPECT_TRUE(cache.Get(k)) << k;
}

}  // namespace
}  // namespace egonav::ui
