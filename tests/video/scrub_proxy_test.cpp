// Scrub proxies: frame k of the proxy is frame k of the source, by a
// sequential read and by seeks; the cache name follows the file and the
// options; a cancelled or failed build leaves no file.
#include <atomic>
#include <fstream>
#include <random>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "core/video/frame_source.h"
#include "core/video/scrub_proxy.h"
#include "tests/test_support.h"
#include "tests/video/video_fixtures.h"

namespace egonav::video {
namespace {

using egonav::testing::TempDir;
using namespace egonav::video::testing;
namespace fs = std::filesystem;

std::vector<cv::Mat> ReadAll(const fs::path& path, int width = 0) {
  auto source = OpenFrameSource(path, {.resize_width_px = width});
  std::vector<cv::Mat> frames;
  while (auto f = source->Next()) frames.push_back(f->image);
  return frames;
}

double Psnr(const cv::Mat& a, const cv::Mat& b) { return cv::PSNR(a, b); }

std::vector<fs::path> FilesIn(const fs::path& dir) {
  std::vector<fs::path> out;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
  return out;
}

TEST(ScrubProxy, FrameKOfTheProxyIsFrameKOfTheSource) {
  TempDir tmp;
  const fs::path video = tmp / "indexed.mp4";
  MakeVideo(video, 50, 60.0, "-bf 3 -g 30");
  ScrubProxyOptions options;
  options.width_px = kWidth;  // same size: the bar code stays readable
  options.keyframe_interval_frames = 8;
  const fs::path proxy = ScrubProxyPath(video, tmp / "proxies", options);
  EXPECT_EQ(BuildScrubProxy(video, proxy, options, {}), 50);
  ASSERT_TRUE(fs::exists(proxy));
  EXPECT_EQ(FilesIn(tmp / "proxies").size(), 1u) << "no partial or log file left beside the proxy";

  const std::vector<cv::Mat> frames = ReadAll(proxy);
  ASSERT_EQ(frames.size(), 50u);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(DecodeIndex(frames[k]), k) << "sequential proxy frame " << k;

  auto source = OpenFrameSource(proxy);
  std::mt19937 rng(3);
  for (int i = 0; i < 20; ++i) {
    const int k = std::uniform_int_distribution<int>(0, 49)(rng);
    ASSERT_TRUE(source->Seek(k));
    auto f = source->Next();
    ASSERT_TRUE(f);
    EXPECT_EQ(DecodeIndex(f->image), k) << "proxy seek to " << k;
  }
}

TEST(ScrubProxy, ScaledProxyKeepsTheFrameOrderAndThePicture) {
  TempDir tmp;
  // The indexed frames at twice their size; the proxy scales them back down.
  const fs::path video = tmp / "indexed_large.mp4";
  MakeVideo(video, 40, 60.0, "-vf scale=" + std::to_string(2 * kWidth) + ":" + std::to_string(2 * kHeight) +
                                 ":flags=neighbor");
  ScrubProxyOptions options;
  options.width_px = kWidth;
  const fs::path proxy = ScrubProxyPath(video, tmp.path(), options);
  BuildScrubProxy(video, proxy, options, {});
  const std::vector<cv::Mat> source = ReadAll(video, kWidth), scaled = ReadAll(proxy);
  ASSERT_EQ(scaled.size(), 40u);
  ASSERT_EQ(scaled[0].size(), cv::Size(kWidth, kHeight));
  for (int k = 0; k < 40; ++k) {
    EXPECT_EQ(DecodeIndex(scaled[k]), k) << "proxy frame " << k;
    EXPECT_GT(Psnr(scaled[k], source[k]), 30.0) << "frame " << k;
  }
}

TEST(ScrubProxy, NameFollowsTheFileAndTheOptions) {
  TempDir tmp;
  const fs::path video = tmp / "walk.mp4";
  MakeVideo(video, 5, 30.0);
  ScrubProxyOptions options;
  const fs::path first = ScrubProxyPath(video, tmp / "p", options);
  EXPECT_EQ(first.parent_path(), tmp / "p");
  EXPECT_EQ(first.filename().string().rfind("walk-", 0), 0u);
  EXPECT_EQ(ScrubProxyPath(video, tmp / "p", options), first) << "stable for an unchanged file";
  // Other names of the same file name the same proxy (egonav proxy ./x.mp4, the studio /abs/x.mp4).
  fs::create_directories(tmp / "sub");
  EXPECT_EQ(ScrubProxyPath(tmp / "sub" / ".." / "walk.mp4", tmp / "p", options), first);
  fs::create_symlink(video, tmp / "link.mp4");
  EXPECT_EQ(ScrubProxyPath(tmp / "link.mp4", tmp / "p", options), first);
  ScrubProxyOptions wider = options;
  wider.width_px = 960;
  EXPECT_NE(ScrubProxyPath(video, tmp / "p", wider), first);
  ScrubProxyOptions exact = options;
  exact.skip_deblocking = false;
  EXPECT_NE(ScrubProxyPath(video, tmp / "p", exact), first) << "a proxy decoded another way is another proxy";
  // A replaced video (another size and time) gets another proxy.
  fs::last_write_time(video, fs::last_write_time(video) + std::chrono::seconds(5));
  EXPECT_NE(ScrubProxyPath(video, tmp / "p", options), first);
  EXPECT_THROW(ScrubProxyPath(tmp / "missing.mp4", tmp / "p", options), Error);
  options.width_px = 15;
  EXPECT_THROW(options.Check(), Error);
}

TEST(ScrubProxy, CancelledBuildLeavesNoFile) {
  TempDir tmp;
  const fs::path video = tmp / "walk.mp4";
  MakeVideo(video, 30, 30.0);
  const fs::path proxy = ScrubProxyPath(video, tmp / "p", {});
  std::atomic<bool> cancel{false};
  int updates = 0;
  Progress progress{[&](std::string_view, int64_t done, int64_t) {
                      ++updates;
                      if (done == 10) cancel = true;
                    },
                    &cancel};
  EXPECT_THROW(BuildScrubProxy(video, proxy, {}, progress), Cancelled);
  EXPECT_GE(updates, 10);
  EXPECT_TRUE(FilesIn(tmp / "p").empty());
}

TEST(ScrubProxy, TwoBuildersOfOneProxyLeaveOneGoodProxy) {
  TempDir tmp;
  const fs::path video = tmp / "indexed.mp4";
  MakeVideo(video, 40, 60.0);
  ScrubProxyOptions options;
  options.width_px = kWidth;
  const fs::path proxy = ScrubProxyPath(video, tmp / "p", options);
  std::thread other([&] { BuildScrubProxy(video, proxy, options, {}); });
  BuildScrubProxy(video, proxy, options, {});
  other.join();
  EXPECT_EQ(FilesIn(tmp / "p").size(), 1u) << "no partial file of either build left";
  const std::vector<cv::Mat> frames = ReadAll(proxy);
  ASSERT_EQ(frames.size(), 40u);
  for (int k = 0; k < 40; ++k) EXPECT_EQ(DecodeIndex(frames[k]), k) << "frame " << k;
}

TEST(ScrubProxy, CorruptVideoIsAnErrorNamingItAndLeavesNoFile) {
  TempDir tmp;
  fs::create_directories(tmp / "p");
  const fs::path video = tmp / "broken.mp4";
  std::ofstream(video) << "not a video at all";
  try {
    BuildScrubProxy(video, tmp / "p" / "broken.proxy.mp4", {}, {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.mp4"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(FilesIn(tmp / "p").empty());
}

TEST(ScrubProxy, PruningRemovesTheLeastRecentlyUsedProxiesAndDeadBuilds) {
  TempDir tmp;
  const auto now = fs::file_time_type::clock::now();
  auto make = [&](const std::string& name, size_t bytes, std::chrono::hours age) {
    std::ofstream(tmp / name) << std::string(bytes, 'x');
    fs::last_write_time(tmp / name, now - age);
  };
  make("a-1.proxy.mp4", 1000, std::chrono::hours(50));  // used longest ago
  make("b-2.proxy.mp4", 1000, std::chrono::hours(40));
  make("c-3.proxy.mp4", 1000, std::chrono::hours(30));
  make("d-4.proxy.mp4", 1000, std::chrono::hours(1));
  make("e-5.proxy.mp4.77-0.partial", 500, std::chrono::hours(30));          // a build that died
  make("e-5.proxy.mp4.77-0.partial.ffmpeg.log", 10, std::chrono::hours(30));
  make("f-6.proxy.mp4.78-0.partial", 500, std::chrono::hours(0));           // a build running now
  make("notes.txt", 5000, std::chrono::hours(100));                         // not ours
  // Keep 2500 bytes of proxies; the oldest ("a") is the one the caller is about to use.
  const uintmax_t removed = PruneScrubProxyFolder(tmp.path(), 2500, tmp / "a-1.proxy.mp4");
  EXPECT_EQ(removed, 2000u + 510u);
  EXPECT_TRUE(fs::exists(tmp / "a-1.proxy.mp4")) << "kept: in use";
  EXPECT_FALSE(fs::exists(tmp / "b-2.proxy.mp4"));
  EXPECT_FALSE(fs::exists(tmp / "c-3.proxy.mp4"));
  EXPECT_TRUE(fs::exists(tmp / "d-4.proxy.mp4"));
  EXPECT_FALSE(fs::exists(tmp / "e-5.proxy.mp4.77-0.partial"));
  EXPECT_FALSE(fs::exists(tmp / "e-5.proxy.mp4.77-0.partial.ffmpeg.log"));
  EXPECT_TRUE(fs::exists(tmp / "f-6.proxy.mp4.78-0.partial"));
  EXPECT_TRUE(fs::exists(tmp / "notes.txt"));
  // A touched proxy counts as just used.
  make("g-7.proxy.mp4", 1000, std::chrono::hours(60));
  TouchScrubProxy(tmp / "g-7.proxy.mp4");
  PruneScrubProxyFolder(tmp.path(), 2000);
  EXPECT_TRUE(fs::exists(tmp / "g-7.proxy.mp4"));
  EXPECT_TRUE(fs::exists(tmp / "d-4.proxy.mp4"));
  EXPECT_FALSE(fs::exists(tmp / "a-1.proxy.mp4"));
  EXPECT_EQ(PruneScrubProxyFolder(tmp / "missing", 0), 0u);
}

}  // namespace
}  // namespace egonav::video
