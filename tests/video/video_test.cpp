#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/util/error.h"
#include "core/video/frame_source.h"
#include "core/video/prefetch_source.h"
#include "core/video/video_file_source.h"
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

using egonav::testing::ErrorOf;

TEST(VideoFile, DeliversFramesInOrderWithTimestamps) {
  TempDir tmp;
  MakeVideo(tmp / "cfr.mp4", 40, 20);
  auto source = OpenFrameSource(tmp / "cfr.mp4");
  EXPECT_EQ(source->Info().width, kWidth);
  EXPECT_EQ(source->Info().height, kHeight);
  EXPECT_NEAR(source->Info().nominal_fps, 20, 0.01);
  EXPECT_EQ(source->Info().frame_count_hint, 40);
  EXPECT_EQ(source->Info().rotation_deg, 0);
  auto frames = ReadAll(*source);
  ASSERT_EQ(frames.size(), 40u);
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(frames[i].index, i);
    EXPECT_EQ(DecodeIndex(frames[i].image), i);
    EXPECT_NEAR(frames[i].t_s, i / 20.0, 1e-3);
    EXPECT_EQ(frames[i].image.type(), CV_8UC3);
  }
  EXPECT_EQ(source->EndWarning(), "");
}

// Presentation timestamps of the video stream as ffprobe reports them.
std::vector<double> FfprobePts(const fs::path& video) {
  std::string cmd = "ffprobe -v error -select_streams v -show_entries frame=pts_time -of csv=p=0 '" +
                    video.string() + "'";
  std::vector<double> pts;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return pts;
  char line[128];
  while (std::fgets(line, sizeof line, pipe))  // skips the empty side-data lines ffprobe adds
    if (std::isdigit(static_cast<unsigned char>(line[0]))) pts.push_back(std::atof(line));
  ::pclose(pipe);
  return pts;
}

TEST(VideoFile, VariableFrameRateTimestampsComeFromTheContainer) {
  TempDir tmp;
  // Frames 0-9 at 30 fps, then 10 fps.
  MakeVideo(tmp / "vfr.mp4", 20, 30,
            "-vf \"setpts='if(lt(N,10),N/30,10/30+(N-10)/10)/TB'\" -fps_mode passthrough");
  std::vector<double> expected = FfprobePts(tmp / "vfr.mp4");
  ASSERT_EQ(expected.size(), 20u);
  auto source = OpenFrameSource(tmp / "vfr.mp4");
  auto frames = ReadAll(*source);
  ASSERT_EQ(frames.size(), 20u);
  // Every frame, the last ones drained from the decoder at the end included.
  for (int i = 0; i < 20; ++i) {
    EXPECT_NEAR(frames[i].t_s, expected[i], 1e-3) << "frame " << i;
    EXPECT_EQ(DecodeIndex(frames[i].image), i);
  }
  EXPECT_NEAR(frames[5].t_s - frames[4].t_s, 1 / 30.0, 2e-3);
  EXPECT_NEAR(frames[14].t_s - frames[12].t_s, 0.2, 2e-3);
}

TEST(VideoFile, ResizesAndConvertsToGrey) {
  TempDir tmp;
  MakeVideo(tmp / "v.mp4", 5, 10);
  auto source = OpenFrameSource(tmp / "v.mp4", {.resize_width_px = 80, .grayscale = true});
  EXPECT_EQ(source->Info().width, 80);
  EXPECT_EQ(source->Info().height, 60);
  EXPECT_EQ(source->Info().source_width, kWidth);
  auto frames = ReadAll(*source);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(frames[3].image.type(), CV_8UC1);
  EXPECT_EQ(frames[3].image.size(), cv::Size(80, 60));
  EXPECT_EQ(DecodeIndex(frames[3].image), 3);
}

// A preview scaled in the colour conversion (one libswscale pass) is the same
// frame as one converted at full size and resized, to within the filters'
// difference, also for a rotated video.
TEST(VideoFile, ScalingWhileConvertingGivesTheResizedFrame) {
  TempDir tmp;
  MakeVideo(tmp / "v.mp4", 5, 10);
  ASSERT_EQ(RunShell("ffmpeg -y -i '" + (tmp / "v.mp4").string() + "' -c copy -metadata:s:v:0 rotate=270 '" +
                     (tmp / "rotated.mp4").string() + "'"), 0);
  for (const char* name : {"v.mp4", "rotated.mp4"}) {
    SCOPED_TRACE(name);
    auto resized = OpenFrameSource(tmp / name, {.resize_width_px = 64});
    auto scaled = OpenFrameSource(tmp / name, {.resize_width_px = 64, .scale_while_converting = true});
    auto a = ReadAll(*resized), b = ReadAll(*scaled);
    ASSERT_EQ(a.size(), 5u);
    ASSERT_EQ(b.size(), a.size());
    for (size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(b[k].image.size(), a[k].image.size());
      EXPECT_EQ(b[k].image.size(), cv::Size(scaled->Info().width, scaled->Info().height));
      EXPECT_EQ(b[k].t_s, a[k].t_s);
      EXPECT_LT(cv::norm(a[k].image, b[k].image, cv::NORM_L1) / a[k].image.total() / 3, 4.0) << "frame " << k;
      const cv::Point2d pa = MarkerCentre(a[k].image), pb = MarkerCentre(b[k].image);
      EXPECT_NEAR(pa.x, pb.x, 1.0);
      EXPECT_NEAR(pa.y, pb.y, 1.0);
    }
  }
}

// A preview read may drop the deblocking filter: every frame and timestamp
// is still there and close to the exact picture, but the filter really is off
// (a coarsely coded moving pattern, which the filter smooths, comes out
// different), and the default read is untouched by the option existing.
TEST(VideoFile, SkippingDeblockingGivesCloseButNotExactFrames) {
  TempDir tmp;
  MakeTestsrcVideo(tmp / "coarse.mp4", 40, 30, 320, 240, "-crf 38 -g 40");
  auto exact_source = OpenFrameSource(tmp / "coarse.mp4");
  auto fast_source = OpenFrameSource(tmp / "coarse.mp4", {.skip_deblocking = true});
  auto exact = ReadAll(*exact_source), fast = ReadAll(*fast_source);
  ASSERT_EQ(exact.size(), 40u);
  ASSERT_EQ(fast.size(), exact.size());
  int differing = 0;
  for (size_t k = 0; k < exact.size(); ++k) {
    EXPECT_EQ(fast[k].t_s, exact[k].t_s);
    const double psnr = cv::PSNR(fast[k].image, exact[k].image);
    EXPECT_GT(psnr, 25.0) << "frame " << k;
    differing += psnr < 100;
  }
  EXPECT_GT(differing, 30) << "the deblocking filter was not skipped";
  auto again = ReadAll(*OpenFrameSource(tmp / "coarse.mp4"));
  for (size_t k = 0; k < exact.size(); ++k)
    EXPECT_EQ(cv::norm(again[k].image, exact[k].image, cv::NORM_INF), 0) << "frame " << k;
}

TEST(VideoFile, SeeksForwardAndBackward) {
  TempDir tmp;
  MakeVideo(tmp / "v.mp4", 30, 10);
  auto source = OpenFrameSource(tmp / "v.mp4");
  ASSERT_TRUE(source->Seek(20));
  auto f = source->Next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->index, 20);
  EXPECT_EQ(DecodeIndex(f->image), 20);
  EXPECT_NEAR(f->t_s, 2.0, 1e-3);
  ASSERT_TRUE(source->Seek(4));
  f = source->Next();
  ASSERT_TRUE(f);
  EXPECT_EQ(DecodeIndex(f->image), 4);
  EXPECT_EQ(source->Next()->index, 5);
  EXPECT_FALSE(source->Seek(30));
}

// cv::VideoCapture (OpenCV 4.6's FFmpeg backend) decoded video files before:
// the pixels are the same, also at sizes that are no multiple of the
// macroblock (coded size larger than the picture; an odd height), 10-bit
// HEVC and full-range YUV, in colour and grey; so are the timestamps (where
// OpenCV reported one: it gives 0 for the frames drained from the decoder at
// the end). (Not for 10-bit H.264 at 1080p: there OpenCV's last 3 rows differ
// by up to 3 from what the ffmpeg CLI and egonav give.)
TEST(VideoFile, SamePixelsAndTimesAsOpenCvsFfmpegBackend) {
  TempDir tmp;
  MakeTestsrcVideo(tmp / "odd.mp4", 24, 30, 170, 98, "-g 10");
  MakeTestsrcVideo(tmp / "odd444.mp4", 24, 30, 170, 97, "-pix_fmt yuv444p");
  MakeTestsrcVideo(tmp / "hevc10.mp4", 24, 30, 320, 240, "-c:v libx265 -pix_fmt yuv420p10le -x265-params log-level=error");
  MakeTestsrcVideo(tmp / "full.mp4", 24, 30, 320, 240, "-pix_fmt yuvj420p");
  for (const char* name : {"odd.mp4", "odd444.mp4", "hevc10.mp4", "full.mp4"}) {
    for (bool grey : {false, true}) {
      SCOPED_TRACE(std::string(name) + (grey ? " grey" : " colour"));
      cv::VideoCapture capture((tmp / name).string(), cv::CAP_FFMPEG);
      auto source = OpenFrameSource(tmp / name, {.grayscale = grey});
      int n = 0;
      double last_ms = -1;
      for (cv::Mat bgr; capture.read(bgr); ++n) {
        auto frame = source->Next();
        ASSERT_TRUE(frame);
        cv::Mat expected = bgr;
        if (grey) cv::cvtColor(bgr, expected, cv::COLOR_BGR2GRAY);
        ASSERT_EQ(frame->image.size(), expected.size());
        EXPECT_EQ(cv::norm(frame->image, expected, cv::NORM_INF), 0) << "frame " << n;
        const double ms = capture.get(cv::CAP_PROP_POS_MSEC);
        if (ms > last_ms) EXPECT_DOUBLE_EQ(frame->t_s, ms / 1000) << "frame " << n;
        last_ms = std::max(last_ms, ms);
      }
      EXPECT_EQ(n, 24);
      EXPECT_FALSE(source->Next());
    }
  }
}

// Rotation tags must come out as FFmpeg's own decoder shows them (OpenCV 4.6
// rotates the wrong way round, opencv issue 22088).
class RotationTag : public ::testing::TestWithParam<int> {};

TEST_P(RotationTag, MatchesFfmpegAutorotate) {
  int tag = GetParam();
  TempDir tmp;
  MakeVideo(tmp / "base.mp4", 3, 10);
  fs::path tagged = tmp / "tagged.mp4", reference = tmp / "ffmpeg.png";
  ASSERT_EQ(RunShell("ffmpeg -y -i '" + (tmp / "base.mp4").string() + "' -c copy -metadata:s:v:0 rotate=" +
                std::to_string(tag) + " '" + tagged.string() + "'"), 0);
  ASSERT_EQ(RunShell("ffmpeg -y -i '" + tagged.string() + "' -frames:v 1 '" + reference.string() + "'"), 0);
  cv::Mat expected = cv::imread(reference.string());
  auto source = OpenFrameSource(tagged);
  auto frame = source->Next();
  ASSERT_TRUE(frame);
  ASSERT_EQ(frame->image.size(), expected.size());
  EXPECT_EQ(source->Info().source_width, expected.cols);
  cv::Point2d ours = MarkerCentre(frame->image), theirs = MarkerCentre(expected);
  EXPECT_NEAR(ours.x, theirs.x, 2);
  EXPECT_NEAR(ours.y, theirs.y, 2);
  // FFmpeg turns the picture counter-clockwise by the tag's angle: with tag 90
  // the top-left marker ends bottom-left; with 270 (= -90, phones) top-right.
  int cw = source->Info().rotation_deg;
  EXPECT_EQ(cw, (360 - tag) % 360);
  cv::Point2d expected_corner = cw == 90 ? cv::Point2d(kHeight - 15, 20)
                                : cw == 180 ? cv::Point2d(kWidth - 20, kHeight - 15)
                                            : cv::Point2d(15, kWidth - 20);
  EXPECT_NEAR(ours.x, expected_corner.x, 2);
  EXPECT_NEAR(ours.y, expected_corner.y, 2);
}

INSTANTIATE_TEST_SUITE_P(Tags, RotationTag, ::testing::Values(90, 180, 270));

TEST(VideoFile, MetaAngleToClockwise) {
  EXPECT_EQ(detail::ClockwiseRotationForMeta(0), 0);
  EXPECT_EQ(detail::ClockwiseRotationForMeta(90), 270);
  EXPECT_EQ(detail::ClockwiseRotationForMeta(-90), 90);
  EXPECT_EQ(detail::ClockwiseRotationForMeta(270), 90);
  EXPECT_EQ(detail::ClockwiseRotationForMeta(180), 180);
}

TEST(VideoFile, TruncatedFileKeepsFramesAndWarns) {
  TempDir tmp;
  MakeVideo(tmp / "full.mp4", 60, 30, "-movflags +faststart");
  std::string bytes;
  {
    std::ifstream in(tmp / "full.mp4", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  {
    std::ofstream out(tmp / "half.mp4", std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  auto source = OpenFrameSource(tmp / "half.mp4");
  auto frames = ReadAll(*source);
  EXPECT_GT(frames.size(), 0u);
  EXPECT_LT(frames.size(), 45u);
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(DecodeIndex(frames[i].image), static_cast<int>(i));
  EXPECT_NE(source->EndWarning().find("truncated"), std::string::npos) << source->EndWarning();
}

// A stream-copied trim starts at a keyframe before its cut, and its edit
// list hides the frames up to the cut: nb_frames counts them, decoding does
// not, and that is no truncation (it had warned "truncated or corrupt").
TEST(VideoFile, AStreamCopiedTrimIsNotCalledTruncated) {
  TempDir tmp;
  MakeVideo(tmp / "full.mp4", 120, 30, "-g 60");
  ASSERT_EQ(RunShell("ffmpeg -y -loglevel error -ss 1.5 -t 2 -i '" + (tmp / "full.mp4").string() +
                     "' -c copy '" + (tmp / "trim.mp4").string() + "'"),
            0);
  auto source = OpenFrameSource(tmp / "trim.mp4");
  const auto frames = ReadAll(*source);
  EXPECT_NEAR(static_cast<double>(frames.size()), 60, 2);
  EXPECT_EQ(source->EndWarning(), "");
  EXPECT_NEAR(static_cast<double>(source->Info().frame_count_hint), static_cast<double>(frames.size()), 2);

  // Variable frame rate (10 fps, then 30): the count is the frames kept, not
  // the trimmed duration times the file's average rate (100 for 150 frames).
  MakeVideo(tmp / "slow.mp4", 30, 10);
  MakeVideo(tmp / "fast.mp4", 150, 30);
  std::ofstream(tmp / "list.txt") << "file '" << (tmp / "slow.mp4").string() << "'\nfile '" << (tmp / "fast.mp4").string()
                                  << "'\n";
  ASSERT_EQ(RunShell("ffmpeg -y -loglevel error -f concat -safe 0 -i '" + (tmp / "list.txt").string() + "' -c copy '" +
                     (tmp / "vfr.mp4").string() + "'"),
            0);
  ASSERT_EQ(RunShell("ffmpeg -y -loglevel error -ss 3.5 -i '" + (tmp / "vfr.mp4").string() + "' -c copy '" +
                     (tmp / "vfr_trim.mp4").string() + "'"),
            0);
  auto vfr = OpenFrameSource(tmp / "vfr_trim.mp4");
  const size_t decoded = ReadAll(*vfr).size();
  EXPECT_GT(decoded, 100u);
  EXPECT_EQ(vfr->Info().frame_count_hint, static_cast<int64_t>(decoded));
  EXPECT_EQ(vfr->EndWarning(), "");
}

TEST(VideoFile, CorruptBytesInsideTheStreamDoNotCrash) {
  TempDir tmp;
  MakeVideo(tmp / "v.mp4", 60, 30, "-movflags +faststart");
  {
    std::fstream f(tmp / "v.mp4", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(tmp / "v.mp4") / 2));
    std::string junk(2000, '\x5a');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  auto source = OpenFrameSource(tmp / "v.mp4");
  auto frames = ReadAll(*source);
  // Decoding stops at the first packet the decoder rejects: the frames before
  // it are kept and the early end is reported. The decoder conceals damage
  // inside a frame, so only the frames before it are known to be intact;
  // timestamps stay increasing.
  ASSERT_GT(frames.size(), 0u);
  EXPECT_EQ(DecodeIndex(frames.front().image), 0);
  for (size_t i = 1; i < frames.size(); ++i) EXPECT_GT(frames[i].t_s, frames[i - 1].t_s);
  if (frames.size() < 57u) EXPECT_NE(source->EndWarning().find("corrupt"), std::string::npos);
}

TEST(VideoFile, BadInputsThrowErrorsNamingTheFile) {
  TempDir tmp;
  fs::path missing = tmp / "missing.mp4";
  EXPECT_NE(ErrorOf([&] { OpenFrameSource(missing); }).find(missing.string() + ": does not exist"), std::string::npos);

  fs::path empty = tmp / "empty.mp4";
  std::ofstream(empty).close();
  EXPECT_NE(ErrorOf([&] { OpenFrameSource(empty); }).find("empty (0 bytes)"), std::string::npos);

  fs::path junk = tmp / "junk.mp4";
  std::ofstream(junk) << std::string(5000, 'x');
  std::string msg = ErrorOf([&] { OpenFrameSource(junk); });
  EXPECT_NE(msg.find(junk.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("not a video"), std::string::npos) << msg;

  fs::path no_images = tmp / "no_images";
  fs::create_directories(no_images);
  std::ofstream(no_images / "notes.txt") << "hello";
  msg = ErrorOf([&] { OpenFrameSource(no_images); });
  EXPECT_NE(msg.find("without images"), std::string::npos) << msg;
  // One stray image is not a sequence ("no camera motion found in 1 frames" had followed).
  cv::imwrite((no_images / "photo.png").string(), IndexedFrame(1));
  EXPECT_EQ(ErrorOf([&] { OpenFrameSource(no_images); }),
            "video: " + no_images.string() + ": holds one image (photo.png); an image sequence needs at least two frames");

  // An mp4 whose only stream is audio: it opens as a container but holds no video frame.
  fs::path audio = tmp / "audio.mp4";
  ASSERT_EQ(RunShell("ffmpeg -y -f lavfi -i sine=d=0.5 -c:a aac '" + audio.string() + "'"), 0);
  msg = ErrorOf([&] { OpenFrameSource(audio); });
  EXPECT_NE(msg.find(audio.string()), std::string::npos) << msg;

  if (::geteuid() != 0) {
    fs::path locked = tmp / "locked.mp4";
    MakeVideo(locked, 2, 10);
    fs::permissions(locked, fs::perms::none);
    EXPECT_NE(ErrorOf([&] { OpenFrameSource(locked); }).find("cannot be read"), std::string::npos);
  }
}

TEST(ImageFolder, TimestampNamesSortByTime) {
  TempDir tmp;
  const double stamps[] = {1341847980.722988, 1341847981.726650, 1341847982.730674, 1341847979.5};
  for (int i = 0; i < 4; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "%.6f.png", stamps[i]);
    cv::imwrite((tmp / name).string(), IndexedFrame(i));
  }
  auto source = OpenFrameSource(tmp.path());
  EXPECT_TRUE(source->Info().is_image_folder);
  auto frames = ReadAll(*source);
  ASSERT_EQ(frames.size(), 4u);
  const int order[] = {3, 0, 1, 2};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(DecodeIndex(frames[i].image), order[i]);
    EXPECT_NEAR(frames[i].t_s, stamps[order[i]], 1e-6);
  }
  EXPECT_NEAR(source->Info().nominal_fps, 3 / (stamps[2] - stamps[3]), 1e-6);
}

// A stray image among timestamped frames is refused by name: numbering them
// all by the folder rate had thrown away every timestamp in silence, and the
// stray image became the last frame.
TEST(ImageFolder, AStrayImageAmongTimestampedFramesIsRefused) {
  TempDir tmp;
  for (int i = 0; i < 3; ++i) cv::imwrite((tmp / (std::to_string(1700000000000 + 33 * i) + ".png")).string(), IndexedFrame(i));
  cv::imwrite((tmp / "cover.png").string(), IndexedFrame(9));
  const std::string message = ErrorOf([&] { OpenFrameSource(tmp.path()); });
  EXPECT_NE(message.find(tmp.path().string()), std::string::npos) << message;
  EXPECT_NE(message.find("3 images named by their timestamps and 1 that are not (cover.png)"), std::string::npos)
      << message;
  fs::remove(tmp / "cover.png");
  auto frames = ReadAll(*OpenFrameSource(tmp.path()));
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_NEAR(frames[2].t_s - frames[0].t_s, 0.066, 1e-6);
}

TEST(ImageFolder, TumRgbTxt) {
  TempDir tmp;
  fs::create_directories(tmp / "rgb");
  std::ofstream list(tmp / "rgb.txt");
  list << "# color images\n# timestamp filename\n";
  for (int i = 0; i < 3; ++i) {
    std::string name = "rgb/img" + std::to_string(i) + ".png";
    cv::imwrite((tmp / name).string(), IndexedFrame(10 + i));
    list << 100.0 + 0.5 * i << " " << name << "\n";
  }
  list.close();
  auto source = OpenFrameSource(tmp.path(), {.grayscale = true});
  auto frames = ReadAll(*source);
  ASSERT_EQ(frames.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(DecodeIndex(frames[i].image), 10 + i);
    EXPECT_DOUBLE_EQ(frames[i].t_s, 100.0 + 0.5 * i);
    EXPECT_EQ(frames[i].image.type(), CV_8UC1);
  }
}

TEST(ImageFolder, NumberedFilesUseFolderFps) {
  TempDir tmp;
  for (int n : {1, 2, 10}) cv::imwrite((tmp / ("frame_" + std::to_string(n) + ".png")).string(), IndexedFrame(n));
  auto source = OpenFrameSource(tmp.path(), {}, 25.0);
  auto frames = ReadAll(*source);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(DecodeIndex(frames[2].image), 10);
  EXPECT_NEAR(frames[2].t_s, 2 / 25.0, 1e-9);
  ASSERT_TRUE(source->Seek(1));
  EXPECT_EQ(DecodeIndex(source->Next()->image), 2);
}

// Phone burst names: the order is the whole name's, numbers compared as
// numbers (the last number alone, the milliseconds, had scrambled them).
TEST(ImageFolder, NamesSortInNaturalOrder) {
  TempDir tmp;
  const char* names[] = {"IMG_20240101_235959_990.jpg", "IMG_20240102_000000_010.jpg", "IMG_20240102_000000_043.jpg",
                         "IMG_20240102_000001_000.jpg", "IMG_20240102_000009_500.jpg", "IMG_20240102_000010_000.jpg"};
  for (int i = 0; i < 6; ++i) cv::imwrite((tmp / names[5 - i]).string(), IndexedFrame(5 - i));
  // macOS's "._" companion of a copied image: hidden, not a frame (it had ended the sequence).
  std::ofstream(tmp / "._IMG_20240102_000000_043.jpg") << "AppleDouble";
  auto source = OpenFrameSource(tmp.path(), {}, 30.0);
  auto frames = ReadAll(*source);
  ASSERT_EQ(frames.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(DecodeIndex(frames[i].image), i) << names[i];
  EXPECT_TRUE(source->EndWarning().empty()) << source->EndWarning();
}

// Timestamps after a prefix, and integer nanoseconds (ROS bag extractors):
// the frames keep their own times.
TEST(ImageFolder, PrefixedAndNanosecondTimestampNames) {
  for (const bool nanoseconds : {false, true}) {
    TempDir tmp;
    const double stamps[] = {1341847980.0, 1341847980.05, 1341847980.15};  // variable rate: a frame missing
    for (int i = 0; i < 3; ++i) {
      char name[64];
      if (nanoseconds)
        std::snprintf(name, sizeof name, "%lld.png", 1341847980000000000LL + 50000000LL * (i == 2 ? 3 : i));
      else
        std::snprintf(name, sizeof name, "frame_%.6f.png", stamps[i]);
      cv::imwrite((tmp / name).string(), IndexedFrame(i));
    }
    auto frames = ReadAll(*OpenFrameSource(tmp.path(), {}, 30.0));
    ASSERT_EQ(frames.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(DecodeIndex(frames[i].image), i);
      EXPECT_NEAR(frames[i].t_s, stamps[i], 1e-6) << (nanoseconds ? "nanoseconds " : "prefixed ") << i;
    }
  }
}

// A phone's "IMG_<date>_<time>.<ms>" ends in a time of day, not in seconds:
// sorted by name (the date first), across midnight too.
TEST(ImageFolder, DateAndTimeOfDayNamesAreNoTimestamps) {
  TempDir tmp;
  const char* names[] = {"IMG_20240101_235959.980.png", "IMG_20240102_000000.010.png"};
  for (int i = 0; i < 2; ++i) cv::imwrite((tmp / names[i]).string(), IndexedFrame(i));
  auto frames = ReadAll(*OpenFrameSource(tmp.path(), {}, 30.0));
  ASSERT_EQ(frames.size(), 2u);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(DecodeIndex(frames[i].image), i) << "read as seconds, 235959.98 came last";
  EXPECT_NEAR(frames[1].t_s, 1 / 30.0, 1e-9) << "at the folder rate";
}

TEST(ImageFolder, UnreadableImageStopsWithWarning) {
  TempDir tmp;
  cv::imwrite((tmp / "0001.png").string(), IndexedFrame(1));
  std::ofstream(tmp / "0002.png") << "not a png";
  auto source = OpenFrameSource(tmp.path());
  EXPECT_EQ(ReadAll(*source).size(), 1u);
  EXPECT_NE(source->EndWarning().find("0002.png"), std::string::npos);
}

TEST(Prefetching, SameFramesAsTheWrappedSource) {
  TempDir tmp;
  MakeVideo(tmp / "v.mp4", 25, 25);
  auto source = PrefetchingSource::Wrap(OpenFrameSource(tmp / "v.mp4", {.grayscale = true}), 3);
  auto frames = ReadAll(*source);
  ASSERT_EQ(frames.size(), 25u);
  for (int i = 0; i < 25; ++i) EXPECT_EQ(DecodeIndex(frames[i].image), i);
  EXPECT_GT(source->DecodeBusySeconds(), 0);
  ASSERT_TRUE(source->Seek(7));
  EXPECT_EQ(DecodeIndex(source->Next()->image), 7);
}

}  // namespace
}  // namespace egonav::video
