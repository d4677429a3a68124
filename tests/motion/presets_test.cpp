#include <gtest/gtest.h>

#include "core/motion/motion_options.h"
#include "core/util/json_io.h"
#include "tests/test_support.h"

namespace egonav::motion {
namespace {

std::string Preset(const std::string& name) {
  return (egonav::testing::SourceDir() / "assets" / "presets" / (name + ".json")).string();
}

bool AnyContains(const std::vector<std::string>& v, const std::string& s) {
  for (const std::string& x : v)
    if (x.find(s) != std::string::npos) return true;
  return false;
}

TEST(Presets, PaperLoadsAsPublishedAndWarns) {
  MotionOptions o = LoadMotionPreset(Preset("paper"));
  EXPECT_EQ(o.name, "paper");
  EXPECT_FALSE(o.notes.empty());
  EXPECT_EQ(o.forward_signal, ForwardSignal::kUnitTranslationPerSecond);
  EXPECT_DOUBLE_EQ(o.v_clip_max, 0.3);
  EXPECT_DOUBLE_EQ(o.w_clip_max_rad_s, 0.5);
  EXPECT_EQ(o.median_window_frames, 5);
  EXPECT_FALSE(o.median_centered);
  EXPECT_EQ(o.smoother, Smoother::kKalman);
  EXPECT_DOUBLE_EQ(o.kalman_r / o.kalman_q, 100.0);
  EXPECT_DOUBLE_EQ(o.backward_threshold, -1.5);
  EXPECT_DOUBLE_EQ(o.TurnThresholdRadPerSecond(60), 0.18);
  EXPECT_EQ(o.min_run_frames, 12);
  std::vector<std::string> w = o.Warnings(60);
  EXPECT_TRUE(AnyContains(w, "forward can never fire")) << ::testing::PrintToString(w);
  EXPECT_TRUE(AnyContains(w, "backward can never fire"));
  EXPECT_TRUE(AnyContains(w, "turn_threshold is per frame"));
  EXPECT_TRUE(AnyContains(w, "saturates"));
  EXPECT_TRUE(AnyContains(w, "causal Kalman"));
}

TEST(Presets, DefaultLoadsConsistentAndWithoutWarnings) {
  MotionOptions o = LoadMotionPreset(Preset("default"));
  EXPECT_EQ(o.name, "default");
  EXPECT_EQ(o.forward_signal, ForwardSignal::kCosine);
  EXPECT_EQ(o.turn_threshold_unit, TurnThresholdUnit::kRadPerSecond);
  EXPECT_TRUE(o.median_centered);
  EXPECT_EQ(o.smoother, Smoother::kRts);
  EXPECT_TRUE(o.Warnings(60).empty()) << ::testing::PrintToString(o.Warnings(60));
  EXPECT_TRUE(o.Warnings(30).empty());
}

TEST(Presets, HeadWornDiffersFromTheDefaultOnlyInHowItReadsTheGaze) {
  nlohmann::json head = ToJson(LoadMotionPreset(Preset("head-worn")));
  nlohmann::json fallback = ToJson(LoadMotionPreset(Preset("default")));
  EXPECT_TRUE(LoadMotionPreset(Preset("head-worn")).Warnings(60).empty());
  std::vector<std::string> differ;
  for (const auto& [key, value] : fallback.items())
    if (key != "name" && key != "notes" && head.at(key) != value) differ.push_back(key);
  EXPECT_EQ(differ, (std::vector<std::string>{"cosine_gaze_tolerance_deg", "path_camera_weight", "turn_threshold"}));
}

TEST(Presets, EveryFieldIsStatedInTheFile) {
  for (const std::string name : {"paper", "default", "head-worn"}) {
    nlohmann::json file = ReadJsonFile(Preset(name), "preset");
    const nlohmann::json all = ToJson(MotionOptions{});
    for (const auto& [key, value] : all.items())
      EXPECT_TRUE(file.contains(key)) << name << ".json does not state '" << key << "'";
  }
}

}  // namespace
}  // namespace egonav::motion
