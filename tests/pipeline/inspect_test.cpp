// `egonav features` / `egonav match`: the arrays they write describe what the
// extractor and matcher did, and an earlier run's arrays are not replaced
// unless asked.
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/dataset/export_hdf5.h"
#include "core/pipeline/episode_check.h"
#include "core/pipeline/inspect.h"
#include "core/pipeline/process.h"
#include "core/video/frame_source.h"
#include "core/util/npy.h"
#include "tests/pipeline/pipeline_fixtures.h"
#include "tests/test_support.h"

namespace egonav::pipeline {
namespace {
namespace fs = std::filesystem;
using testing::ErrorOf;
using testing::TempDir;

// A textured image and the same image shifted by (dx, dy) pixels.
void WriteShiftedPair(const fs::path& a, const fs::path& b, int dx, int dy) {
  cv::Mat texture(400, 520, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(texture, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 2.0);
  cv::equalizeHist(texture, texture);
  const cv::Rect window(40, 40, 440, 320);
  cv::imwrite(a.string(), texture(window));
  cv::imwrite(b.string(), texture(window - cv::Point(dx, dy)));
}

TEST(Inspect, MatchesOfAShiftedImageShowTheShift) {
  TempDir dir;
  WriteShiftedPair(dir / "a.png", dir / "b.png", 6, -4);
  ProcessOptions options;  // ORB + mutual nearest neighbour
  const nlohmann::json summary = WriteMatches(options, dir / "a.png", dir / "b.png", dir / "m");

  const std::vector<float> kp0 = ReadNpy(dir / "m" / "keypoints0.npy").Values<float>();
  const std::vector<float> kp1 = ReadNpy(dir / "m" / "keypoints1.npy").Values<float>();
  const NpyArray matches = ReadNpy(dir / "m" / "matches.npy");
  ASSERT_EQ(matches.shape.size(), 2u);
  EXPECT_EQ(matches.shape[0], summary["matches"].get<int64_t>());
  EXPECT_EQ(ReadNpy(dir / "m" / "matches0.npy").shape[0], static_cast<int64_t>(kp0.size() / 2));
  const std::vector<int64_t> pairs = matches.Values<int64_t>();
  ASSERT_GT(pairs.size(), 200u);
  size_t consistent = 0;
  for (size_t m = 0; m < pairs.size(); m += 2) {
    const size_t i = static_cast<size_t>(pairs[m]), j = static_cast<size_t>(pairs[m + 1]);
    // Content at (x, y) in a is at (x + 6, y - 4) in b.
    if (std::hypot(kp1[2 * j] - kp0[2 * i] - 6, kp1[2 * j + 1] - kp0[2 * i + 1] + 4) < 3.0) ++consistent;
  }
  EXPECT_GT(consistent, pairs.size() / 2 * 93 / 100) << consistent << " of " << pairs.size() / 2;
}

// A blank image has no keypoints; its arrays still have the descriptor's
// width, so code that stacks them needs no special case.
TEST(Inspect, NoKeypointsGiveArraysOfTheDescriptorsWidth) {
  TempDir dir;
  cv::imwrite((dir / "blank.png").string(), cv::Mat(240, 320, CV_8UC1, cv::Scalar(128)));
  ProcessOptions options;  // ORB: 32-byte descriptors
  EXPECT_EQ(WriteFeatures(options, dir / "blank.png", dir / "orb")["keypoints"], 0);
  EXPECT_EQ(ReadNpy(dir / "orb" / "descriptors.npy").shape, (std::vector<int64_t>{0, 32}));
  EXPECT_EQ(ReadNpy(dir / "orb" / "keypoints.npy").shape, (std::vector<int64_t>{0, 2}));
  options.extractor.type = "sift";
  WriteFeatures(options, dir / "blank.png", dir / "sift");
  EXPECT_EQ(ReadNpy(dir / "sift" / "descriptors.npy").shape, (std::vector<int64_t>{0, 128}));
}

TEST(Inspect, AnEarlierRunIsReplacedOnlyWhenAsked) {
  TempDir dir;
  WriteShiftedPair(dir / "a.png", dir / "b.png", 3, 3);
  ProcessOptions options;
  const int64_t n = WriteFeatures(options, dir / "a.png", dir / "f")["keypoints"].get<int64_t>();
  EXPECT_EQ(ReadNpy(dir / "f" / "keypoints.npy").shape, (std::vector<int64_t>{n, 2}));
  EXPECT_EQ(ReadNpy(dir / "f" / "descriptors.npy").shape[0], n);

  const fs::file_time_type written = fs::last_write_time(dir / "f" / "keypoints.npy");
  const std::string error = ErrorOf([&] { WriteFeatures(options, dir / "b.png", dir / "f"); });
  EXPECT_NE(error.find((dir / "f").string()), std::string::npos) << error;
  EXPECT_NE(error.find("already holds keypoints.npy"), std::string::npos) << error;
  EXPECT_EQ(fs::last_write_time(dir / "f" / "keypoints.npy"), written);
  EXPECT_NE(ErrorOf([&] { WriteMatches(options, dir / "a.png", dir / "b.png", dir / "f"); }), "")
      << "a match into a features folder replaces none of its files, but it would mix two runs' arrays";

  options.extractor.max_keypoints = 50;
  EXPECT_EQ(WriteFeatures(options, dir / "b.png", dir / "f", /*overwrite=*/true)["keypoints"], 50);
  EXPECT_EQ(ReadNpy(dir / "f" / "keypoints.npy").shape[0], 50);
  // Replacing a match run by a features run leaves none of the match's arrays.
  WriteMatches(options, dir / "a.png", dir / "b.png", dir / "f", /*overwrite=*/true);
  WriteFeatures(options, dir / "a.png", dir / "f", /*overwrite=*/true);
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir / "f")) files += entry.path().extension() == ".npy";
  EXPECT_EQ(files, 3u) << "keypoints, scores and descriptors only";
}

// `egonav episodes` on a file whose images it is reading: a cancel ends the
// listing (exit 130) instead of being reported as that file's error.
TEST(EpisodeCheck, CancelWhileReadingImagesStopsTheListing) {
  TempDir dir;
  ProcessOptions options;
  options.allow_no_motion = true;
  options.instruction = "Stand still.";
  const fs::path video = testing::StaticVideo(dir / "still.avi");
  dataset::Session session = ProcessVideo(video, options);
  auto source = video::OpenFrameSource(video);
  const std::vector<fs::path> files = dataset::ExportAloha(session, *source, dir / "hdf5", {}, {});
  ASSERT_EQ(files.size(), 1u);
  dataset::AlohaImageReader reader(files[0]);
  ASSERT_GT(reader.Samples(), 3);
  EXPECT_EQ(cv::norm(reader.Read(2), dataset::ReadAlohaImage(files[0], 2), cv::NORM_INF), 0);
  EXPECT_NE(ErrorOf([&] { reader.Read(reader.Samples()); }).find("out of range"), std::string::npos);

  const std::vector<EpisodeCheck> fine = CheckAlohaEpisodes(files);
  ASSERT_TRUE(fine[0].episode.has_value()) << fine[0].error;
  std::atomic<bool> cancel{false};
  int reports = 0;
  const Progress progress{[&](std::string_view, int64_t, int64_t) { cancel = ++reports == 3; }, &cancel};
  EXPECT_THROW(CheckAlohaEpisodes(files, "cam_high", progress), Cancelled);
}

}  // namespace
}  // namespace egonav::pipeline
