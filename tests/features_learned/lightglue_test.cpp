// LightGlue against the outputs of the original PyTorch code (golden_lightglue,
// seeded random weights, adaptivity off), plus adaptivity, empty inputs and
// bad weights.
#include <gtest/gtest.h>

#include <regex>

#include "core/features/learned/learned_features.h"
#include "tests/features_learned/golden_util.h"
#include "tests/test_support.h"

namespace egonav::features {
namespace {

using testing_util::ReadF32Matrix;

LightGlueOptions GoldenOptions(const std::filesystem::path& dir) {
  LightGlueOptions o;
  o.weights_path = (dir / "lightglue_random_seed0.pth").string();
  o.adaptive = false;
  o.filter_threshold = 0.1f;
  return o;
}

Features LoadInput(const std::filesystem::path& pair, int side) {
  const std::string s = std::to_string(side);
  cv::Mat kp = ReadF32Matrix(pair / ("in_keypoints" + s + ".npy"));
  Features f;
  for (int r = 0; r < kp.rows; ++r) f.keypoints_px.emplace_back(kp.at<float>(r, 0), kp.at<float>(r, 1));
  f.scores.assign(kp.rows, 1.f);
  f.descriptors = ReadF32Matrix(pair / ("in_descriptors" + s + ".npy"));
  const bool kitti = pair.filename().string().find("kitti") != std::string::npos;
  f.image_size = kitti ? cv::Size(1226, 370) : cv::Size(640, 480);
  return f;
}

std::vector<int64_t> ReadInt64(const std::filesystem::path& path) { return ReadNpy(path).Values<int64_t>(); }

std::vector<std::filesystem::path> Pairs(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> pairs;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_directory()) pairs.push_back(e.path());
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Gap between the largest and second largest of `n` values at `p` with `stride`.
float Gap(const float* p, int n, int stride) {
  float a = -1e30f, b = -1e30f;
  for (int k = 0; k < n; ++k) {
    const float v = p[k * stride];
    if (v > a) {
      b = a;
      a = v;
    } else if (v > b) {
      b = v;
    }
  }
  return a - b;
}

TEST(LightGlueGolden, LogAssignmentAndMatchesMatchReference) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "golden_lightglue");
  LightGlue lg(GoldenOptions(dir));
  LightGlueOptions no_threshold = GoldenOptions(dir);
  no_threshold.filter_threshold = 0.f;
  LightGlue lg0(no_threshold);
  EXPECT_EQ(lg.num_layers(), 9);
  const auto pairs = Pairs(dir);
  ASSERT_EQ(pairs.size(), 3u);
  for (const auto& pair : pairs) {
    Features f0 = LoadInput(pair, 0), f1 = LoadInput(pair, 1);
    LightGlueResult r = lg.Run(f0, f1);
    EXPECT_EQ(r.stop_layer, 9);
    cv::Mat ref = ReadF32Matrix(pair / "log_assignment.npy");
    ASSERT_EQ(r.log_assignment.size(), ref.size());
    const double err = cv::norm(r.log_assignment, ref, cv::NORM_INF);
    std::cout << pair.filename().string() << ": max |log_assignment err| " << err << "\n";
    EXPECT_LE(err, 1e-4);

    // Thresholded matches (all -1 with random weights) and scores.
    const std::vector<int64_t> m_th = ReadInt64(pair / "matches0_th0.1.npy");
    for (size_t i = 0; i < m_th.size(); ++i) EXPECT_EQ(r.matches0[i], m_th[i]);
    cv::Mat ref_scores = ReadF32Matrix(pair / "matching_scores0.npy");
    for (int i = 0; i < ref_scores.rows; ++i) EXPECT_NEAR(r.matching_scores0[i], ref_scores.at<float>(i), 1e-4);

    // Mutual matches without threshold, where the reference decision is clear.
    LightGlueResult r0 = lg0.Run(f0, f1);
    const std::vector<int64_t> mutual = ReadInt64(pair / "matches0_mutual_nothreshold.npy");
    const int m = ref.rows - 1, n = ref.cols - 1;
    int compared = 0, reference_matches = 0;
    for (int i = 0; i < m; ++i) {
      const float* row = ref.ptr<float>(i);
      if (Gap(row, n, 1) < 1e-3f) continue;
      const int j = static_cast<int>(std::max_element(row, row + n) - row);
      if (Gap(ref.ptr<float>(0) + j, m, ref.cols) < 1e-3f) continue;
      EXPECT_EQ(r0.matches0[i], mutual[i]) << pair.filename() << " row " << i;
      ++compared;
      reference_matches += mutual[i] >= 0;
    }
    EXPECT_GT(compared, m / 2);
    EXPECT_GE(reference_matches, 3);
    for (const Match& match : r0.matches) {
      EXPECT_EQ(r0.matches1[match.index1], match.index0);
      EXPECT_GT(match.score, 0.f);
    }
  }
}

TEST(LightGlue, AdaptivityThatNeverTriggersChangesNothing) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "golden_lightglue");
  const auto pair = Pairs(dir).front();
  Features f0 = LoadInput(pair, 0), f1 = LoadInput(pair, 1);
  LightGlueResult fixed = LightGlue(GoldenOptions(dir)).Run(f0, f1);
  LightGlueOptions o = GoldenOptions(dir);
  o.adaptive = true;
  o.depth_confidence = 1.f;  // the confident ratio can never exceed 1
  o.width_confidence = 1.f;  // keeps every point with matchability > 0
  LightGlueResult adaptive = LightGlue(o).Run(f0, f1);
  EXPECT_EQ(adaptive.stop_layer, 9);
  EXPECT_EQ(adaptive.rows0.size(), f0.size());
  for (int p : adaptive.prune0) EXPECT_EQ(p, 9);
  EXPECT_EQ(cv::norm(adaptive.log_assignment, fixed.log_assignment, cv::NORM_INF), 0.0);
}

TEST(LightGlue, AdaptivePruningKeepsIndicesConsistent) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "golden_lightglue");
  const auto pair = Pairs(dir).front();
  Features f0 = LoadInput(pair, 0), f1 = LoadInput(pair, 1);
  LightGlueOptions o = GoldenOptions(dir);
  o.adaptive = true;
  o.depth_confidence = -1;
  o.filter_threshold = 0.f;
  // Random weights: find a setting that prunes some but not all points.
  LightGlueResult r;
  for (float width : {0.99f, 0.95f, 0.9f, 0.8f, 0.7f, 0.6f, 0.5f}) {
    o.width_confidence = width;
    r = LightGlue(o).Run(f0, f1);
    if (!r.rows0.empty() && r.rows0.size() < f0.size() && !r.cols1.empty()) break;
  }
  ASSERT_LT(r.rows0.size(), f0.size());
  ASSERT_FALSE(r.rows0.empty());
  EXPECT_EQ(r.stop_layer, 9);
  EXPECT_EQ(r.log_assignment.rows, static_cast<int>(r.rows0.size()) + 1);
  EXPECT_EQ(r.log_assignment.cols, static_cast<int>(r.cols1.size()) + 1);
  for (int i : r.rows0) EXPECT_EQ(r.prune0[i], 9);
  for (const Match& m : r.matches) {
    EXPECT_EQ(r.matches0[m.index0], m.index1);
    EXPECT_EQ(r.matches1[m.index1], m.index0);
    EXPECT_EQ(r.prune0[m.index0], 9);
  }
}

TEST(LightGlue, EmptySidesGiveNoMatches) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "golden_lightglue");
  const auto pair = Pairs(dir).front();
  Features f0 = LoadInput(pair, 0);
  Features empty;
  empty.descriptors = cv::Mat(0, 256, CV_32F);
  empty.image_size = cv::Size(640, 480);
  for (bool adaptive : {false, true}) {
    LightGlueOptions o = GoldenOptions(dir);
    o.adaptive = adaptive;
    LightGlue lg(o);
    EXPECT_TRUE(lg.MatchFeatures(f0, empty).empty());
    EXPECT_TRUE(lg.MatchFeatures(empty, f0).empty());
    EXPECT_TRUE(lg.MatchFeatures(empty, empty).empty());
    LightGlueResult r = lg.Run(f0, empty);
    EXPECT_EQ(r.matches0, std::vector<int>(f0.size(), -1));
    EXPECT_TRUE(r.log_assignment.empty());
  }
  // Pruning everything away (matchability never above 1 - 1e-7) is not a crash either.
  LightGlueOptions o = GoldenOptions(dir);
  o.adaptive = true;
  o.depth_confidence = -1;
  o.width_confidence = 1e-7f;
  EXPECT_TRUE(LightGlue(o).MatchFeatures(f0, LoadInput(pair, 1)).empty());
  // ORB-like binary descriptors are refused with a clear message.
  Features orb = f0;
  orb.descriptors = cv::Mat(static_cast<int>(f0.size()), 32, CV_8U, cv::Scalar(0));
  EXPECT_THROW(LightGlue(GoldenOptions(dir)).MatchFeatures(orb, f0), Error);
}

std::string ErrorOf(const LightGlueOptions& o) {
  return testing::ErrorOf([&] { LightGlue lg(o); });
}

TEST(LightGlueWeights, ReleasedKeyNamesAreRenamed) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "golden_lightglue");
  testing::TempDir tmp;
  StateDict sd = LoadStateDict(dir / "lightglue_random_seed0.pth", "weights");
  StateDict old;
  static const std::regex current(R"(^transformers\.(\d+)\.(self_attn|cross_attn)\.(.*)$)");
  for (auto& [k, v] : sd) {
    std::smatch m;
    if (std::regex_match(k, m, current)) old[m[2].str() + "." + m[1].str() + "." + m[3].str()] = v;
    else if (k != "confidence_thresholds") old[k] = v;  // the release predates this buffer
  }
  ASSERT_TRUE(old.count("self_attn.3.Wqkv.weight"));
  SaveStateDict(tmp / "released_names.pth", old);
  LightGlueOptions o = GoldenOptions(dir);
  o.weights_path = (tmp / "released_names.pth").string();
  const auto pair = Pairs(dir).front();
  Features f0 = LoadInput(pair, 0), f1 = LoadInput(pair, 1);
  LightGlueResult a = LightGlue(o).Run(f0, f1);
  LightGlueResult b = LightGlue(GoldenOptions(dir)).Run(f0, f1);
  EXPECT_EQ(cv::norm(a.log_assignment, b.log_assignment, cv::NORM_INF), 0.0);
}

TEST(LightGlueWeights, WrongArchitecturesGiveClearErrors) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "golden_lightglue");
  testing::TempDir tmp;
  StateDict sd = LoadStateDict(dir / "lightglue_random_seed0.pth", "weights");

  StateDict disk = sd;  // DISK LightGlue: 128-d descriptors projected to 256
  disk["input_proj.weight"] = {{256, 128}, std::vector<float>(256 * 128, 0.f)};
  disk["input_proj.bias"] = {{256}, std::vector<float>(256, 0.f)};
  SaveStateDict(tmp / "disk_lightglue.pth", disk);
  LightGlueOptions o;
  o.weights_path = (tmp / "disk_lightglue.pth").string();
  std::string e = ErrorOf(o);
  EXPECT_NE(e.find("128-d descriptors"), std::string::npos) << e;
  EXPECT_NE(e.find("disk_lightglue.pth"), std::string::npos) << e;

  StateDict broken = sd;
  broken.erase("transformers.4.cross_attn.to_v.bias");
  broken["log_assignment.2.final_proj.weight"] = {{128, 256}, std::vector<float>(128 * 256, 0.f)};
  SaveStateDict(tmp / "broken.pth", broken);
  o.weights_path = (tmp / "broken.pth").string();
  e = ErrorOf(o);
  EXPECT_NE(e.find("missing key(s): transformers.4.cross_attn.to_v.bias"), std::string::npos) << e;
  EXPECT_NE(e.find("log_assignment.2.final_proj.weight is 128x256, expected 256x256"), std::string::npos) << e;

  o.weights_path = (dir / ".." / "golden_superpoint" / "superpoint_random_seed0.pth").string();
  e = ErrorOf(o);
  EXPECT_NE(e.find("not a LightGlue checkpoint"), std::string::npos) << e;

  o.weights_path = (tmp / "superpoint_lightglue.pth").string();
  e = ErrorOf(o);
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  EXPECT_NE(e.find("cvg/LightGlue/releases"), std::string::npos) << e;
}

TEST(LightGlueOptionsJson, RoundTripsAndRejectsNonsense) {
  LightGlueOptions o;
  o.weights_path = "/w/lg.pth";
  o.depth_confidence = -1;
  o.adaptive = false;
  EXPECT_EQ(ToJson(LightGlueOptionsFromJson(ToJson(o), "test")), ToJson(o));
  nlohmann::json j = ToJson(o);
  j["width_confidence"] = 1.5;
  EXPECT_THROW(LightGlueOptionsFromJson(j, "test"), Error);
  j = ToJson(o);
  j["filter_threshold"] = 1.0;
  EXPECT_THROW(LightGlueOptionsFromJson(j, "test"), Error);
}

TEST(LearnedWeights, DefaultFolderFollowsEnvironment) {
  const char* old = std::getenv("EGONAV_WEIGHTS");
  std::string saved = old ? old : "";
  setenv("EGONAV_WEIGHTS", "/opt/w", 1);
  EXPECT_EQ(DefaultWeightsDir(), std::filesystem::path("/opt/w"));
  EXPECT_EQ(SuperPointOptions{}.ResolvedWeightsPath(), std::filesystem::path("/opt/w/superpoint_v1.pth"));
  EXPECT_EQ(LightGlueOptions{}.ResolvedWeightsPath(), std::filesystem::path("/opt/w/superpoint_lightglue.pth"));
  unsetenv("EGONAV_WEIGHTS");
  EXPECT_NE(DefaultWeightsDir().string().find("egonav/weights"), std::string::npos);
  if (old) setenv("EGONAV_WEIGHTS", saved.c_str(), 1);
}

}  // namespace
}  // namespace egonav::features
