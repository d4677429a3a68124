#include "core/vo/feature_log.h"

#include <filesystem>
#include <fstream>
#include <numeric>
#include <cstring>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/features/features.h"
#include "core/util/error.h"
#include "core/vo/relpose_eval.h"
#include "core/vo/visual_odometry.h"
#include "tests/test_support.h"
#include "tests/vo/vo_test_support.h"

namespace egonav::vo {
namespace {
namespace fs = std::filesystem;

MeasuredPair RandomPair(int64_t frame, int64_t keyframe, size_t n_kp, size_t n_kf_kp, std::mt19937& rng) {
  std::uniform_real_distribution<float> x(0.f, 639.9f), y(0.f, 359.9f);
  MeasuredPair m;
  m.frame = frame;
  m.keyframe = keyframe;
  m.essential = frame % 2 == 0;
  for (size_t i = 0; i < n_kp; ++i) m.keypoints_px.emplace_back(x(rng), y(rng));
  if (keyframe >= 0)
    for (size_t i = 0; i < n_kp / 2; ++i) {
      m.matches.push_back({static_cast<int>(rng() % n_kf_kp), static_cast<int>(i * 2), 0.5f});
      m.inlier.push_back(static_cast<uint8_t>(rng() % 3 != 0));
    }
  return m;
}

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void WriteBytes(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

TEST(FeatureLog, RoundTripsKeypointsToAnEighthPixelAndMatchesExactly) {
  egonav::testing::TempDir dir;
  std::mt19937 rng(7);
  std::vector<MeasuredPair> written = {RandomPair(0, -1, 900, 0, rng), RandomPair(2, 0, 1200, 900, rng),
                                       RandomPair(4, 0, 37, 900, rng), RandomPair(6, 4, 0, 37, rng)};
  {
    FeatureLogWriter log(dir / "log.bin");
    for (const auto& m : written) log.Append(m);
    log.Commit({{"camera_width", 640}});
  }
  FeatureLogReader reader(dir / "log.bin");
  EXPECT_EQ(reader.RecordCount(), written.size());
  EXPECT_EQ(reader.Footer().at("camera_width"), 640);
  EXPECT_EQ(reader.Footer().at("records"), written.size());
  for (const MeasuredPair& w : written) {
    SCOPED_TRACE("frame " + std::to_string(w.frame));
    std::optional<MeasuredPair> r = reader.Read(w.frame);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->keyframe, w.keyframe);
    EXPECT_EQ(r->essential, w.essential);
    ASSERT_EQ(r->keypoints_px.size(), w.keypoints_px.size());
    for (size_t i = 0; i < w.keypoints_px.size(); ++i) {
      EXPECT_NEAR(r->keypoints_px[i].x, w.keypoints_px[i].x, 1.0 / 16 + 1e-4);
      EXPECT_NEAR(r->keypoints_px[i].y, w.keypoints_px[i].y, 1.0 / 16 + 1e-4);
    }
    ASSERT_EQ(r->matches.size(), w.matches.size());
    for (size_t i = 0; i < w.matches.size(); ++i) {
      EXPECT_EQ(r->matches[i].index0, w.matches[i].index0);
      EXPECT_EQ(r->matches[i].index1, w.matches[i].index1);
    }
    EXPECT_EQ(r->inlier, w.inlier);
  }
  EXPECT_FALSE(reader.Read(1));  // not measured
  EXPECT_FALSE(reader.Read(100));
  EXPECT_EQ(reader.MeasuredAtOrBefore(-1), -1);
  EXPECT_EQ(reader.MeasuredAtOrBefore(0), 0);
  EXPECT_EQ(reader.MeasuredAtOrBefore(3), 2);
  EXPECT_EQ(reader.MeasuredAtOrBefore(1000), 6);
}

TEST(FeatureLog, AnUncommittedLogLeavesNoFile) {
  egonav::testing::TempDir dir;
  std::mt19937 rng(1);
  {
    FeatureLogWriter log(dir / "log.bin");
    log.Append(RandomPair(0, -1, 100, 0, rng));
  }  // a cancelled run: destroyed without Commit
  EXPECT_TRUE(fs::is_empty(dir.path())) << "neither the log nor its temporary file may remain";
}

TEST(FeatureLog, FramesOutOfOrderAreAnError) {
  egonav::testing::TempDir dir;
  std::mt19937 rng(1);
  FeatureLogWriter log(dir / "log.bin");
  log.Append(RandomPair(5, -1, 10, 0, rng));
  EXPECT_THROW(log.Append(RandomPair(5, -1, 10, 0, rng)), Error);
}

TEST(FeatureLog, DamagedFilesGiveErrorsNamingTheFile) {
  egonav::testing::TempDir dir;
  std::mt19937 rng(3);
  {
    FeatureLogWriter log(dir / "log.bin");
    log.Append(RandomPair(0, -1, 500, 0, rng));
    log.Append(RandomPair(1, 0, 500, 500, rng));
    log.Commit({});
  }
  const std::string good = ReadBytes(dir / "log.bin");
  auto expect_error = [&](const std::string& bytes, const std::string& problem, bool on_read) {
    WriteBytes(dir / "bad.bin", bytes);
    try {
      FeatureLogReader reader(dir / "bad.bin");
      ASSERT_TRUE(on_read) << "opened a damaged log";
      reader.Read(0);
      reader.Read(1);
      FAIL() << "read a damaged record";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.bin"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    }
  };
  expect_error(good.substr(0, good.size() - 40), "truncated", false);
  expect_error("not a log at all, just some text that is long enough", "not an egonav feature log", false);
  std::string flipped = good;
  flipped[16 + 5] ^= 0x5A;  // inside the first record's compressed bytes
  flipped[good.size() / 3] ^= 0x5A;
  expect_error(flipped, "damaged", true);
  // A trailer whose sizes only add up modulo 2^64 (the index would be read past its buffer).
  std::string wrapped = good;
  const uint64_t huge_footer = ~uint64_t{0} - 100;
  std::memcpy(wrapped.data() + wrapped.size() - 32 + 16, &huge_footer, 8);
  expect_error(wrapped, "damaged", false);
  const uint64_t past_end = good.size();
  std::string outside = good;
  std::memcpy(outside.data() + outside.size() - 32, &past_end, 8);
  expect_error(outside, "damaged", false);
  EXPECT_THROW(FeatureLogReader(dir / "missing.bin"), Error);
}

// A textured plane far away: rotations of the camera are homographies.
cv::Mat Texture() {
  cv::Mat noise(480, 640, CV_8UC1);
  cv::RNG rng(11);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
  cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
  return noise;
}

// The log holds one record per measured frame, and each record is what the
// frame's diagnostics counted: its keypoints, its matches to its keyframe and
// the inliers of the model VO kept.
void ExpectLogAgreesWithDiagnostics(const std::vector<VoFrame>& frames, const FeatureLogReader& reader) {
  size_t measured = 0;
  for (const VoFrame& f : frames) {
    SCOPED_TRACE("frame " + std::to_string(f.index));
    std::optional<MeasuredPair> m = reader.Read(f.index);
    ASSERT_EQ(m.has_value(), f.diagnostics.measured);
    if (!m) continue;
    ++measured;
    EXPECT_EQ(static_cast<int>(m->keypoints_px.size()), f.diagnostics.keypoints);
    EXPECT_EQ(static_cast<int>(m->matches.size()), f.diagnostics.matches);
    const int inliers = std::accumulate(m->inlier.begin(), m->inlier.end(), 0);
    EXPECT_EQ(inliers, f.diagnostics.inliers);
    if (m->essential) {  // E gave this interval its translation
      EXPECT_EQ(f.diagnostics.status, FrameStatus::kOk);
      EXPECT_TRUE(f.motion.translation_valid);
    }
    if (m->keyframe >= 0) {
      EXPECT_EQ(m->keyframe, f.diagnostics.keyframe);
      std::optional<MeasuredPair> kf = reader.Read(m->keyframe);
      ASSERT_TRUE(kf) << "a keyframe is a measured frame";
      for (const features::Match& match : m->matches) ASSERT_LT(match.index0, static_cast<int>(kf->keypoints_px.size()));
    }
  }
  EXPECT_EQ(measured, reader.RecordCount());
}

TEST(FeatureLog, VoLogsEveryMeasuredFrameAsItsDiagnosticsCountIt) {
  egonav::testing::TempDir dir;
  const cv::Mat base = Texture();
  testing::Pipeline p("orb", 800);
  VoOptions options;
  options.frame_stride = 2;
  VisualOdometry vo(options, testing::TumCamera(), *p.extractor, *p.matcher);
  FeatureLogWriter log(dir / "log.bin");
  vo.SetMeasurementObserver([&](const MeasuredPair& m) { log.Append(m); });
  for (int i = 0; i < 25; ++i) {
    Eigen::Matrix3d R(Eigen::AngleAxisd(0.5 * i * 3.14159265 / 180, Eigen::Vector3d::UnitY()));
    // Measured frame 14 is blank: it fails, and the keyframe restarts after it.
    cv::Mat image = i == 14 ? cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)) : testing::Rotated(base, testing::TumCamera(), R);
    vo.AddFrame(i, i / 60.0, image);
  }
  std::vector<VoFrame> frames = vo.Finish();
  log.Commit({});
  FeatureLogReader reader(dir / "log.bin");
  EXPECT_GE(reader.RecordCount(), 12u);
  ExpectLogAgreesWithDiagnostics(frames, reader);
  ASSERT_TRUE(reader.Read(14) && reader.Read(15));
  EXPECT_EQ(reader.Read(14)->keypoints_px.size(), 0u);
  EXPECT_EQ(reader.Read(15)->keyframe, -1) << "after a failure without keypoints there is no keyframe";
}

TEST(FeatureLog, VoLogsTheEssentialMatrixInliersOfTranslatingFrames) {
  EGONAV_REQUIRE_SHARED_DATA(data, "tum_fr3_office");
  egonav::testing::TempDir dir;
  auto pairs = ReadRelPosePairs(data / "pairs_with_gt.txt");
  testing::Pipeline p("sift", 2000);
  VisualOdometry vo({}, testing::TumCamera(), *p.extractor, *p.matcher);
  FeatureLogWriter log(dir / "log.bin");
  vo.SetMeasurementObserver([&](const MeasuredPair& m) { log.Append(m); });
  for (int i = 0; i <= 4; ++i) {
    const std::string& name = i == 0 ? pairs[1].name0 : pairs[i].name1;
    vo.AddFrame(i, i * 1.0, cv::imread((data / name).string(), cv::IMREAD_GRAYSCALE));
  }
  std::vector<VoFrame> frames = vo.Finish();
  log.Commit({});
  FeatureLogReader reader(dir / "log.bin");
  ExpectLogAgreesWithDiagnostics(frames, reader);
  int essential = 0;
  for (int i = 1; i <= 4; ++i) essential += reader.Read(i)->essential;
  EXPECT_EQ(essential, 4) << "each pair of this chain translates enough for E";
}

}  // namespace
}  // namespace egonav::vo
