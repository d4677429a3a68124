// The realistic check of SPEC §7: a synthetic head-worn walk with perfect
// poses through the whole motion stage, scored against the intent labels.
#include <iostream>

#include <gtest/gtest.h>

#include "core/geometry/relative_motion.h"
#include "core/motion/label_eval.h"
#include "core/motion/motion_pipeline.h"
#include "synthetic_walk.h"
#include "tests/test_support.h"

namespace egonav::motion {
namespace {

MotionOptions Preset(const std::string& name) {
  return LoadMotionPreset((egonav::testing::SourceDir() / "assets" / "presets" / (name + ".json")).string());
}

struct Scored {
  MotionResult result;
  LabelEvaluation eval;
};

Scored RunWalk(const MotionOptions& options, const testing::WalkParams& params) {
  auto walk = testing::GenerateWalk(testing::StandardScenario(), params);
  auto motions = geometry::RelativeMotionsFromPoses(walk.poses);
  Scored s{RunMotionPipeline(motions, options, params.fps), {}};
  std::vector<Action> predicted;
  for (const FrameSignals& f : s.result.frames) predicted.push_back(f.action);
  s.eval = EvaluateLabels(predicted, walk.intent);
  std::cout << options.name << " @ " << params.fps << " fps: " << ToJson(s.eval).dump() << "\n";
  return s;
}

TEST(SyntheticWalk, DefaultPresetLabelsTheIntent) {
  for (double fps : {60.0, 30.0}) {
    testing::WalkParams params;
    params.fps = fps;
    Scored s = RunWalk(Preset("default"), params);
    EXPECT_GE(s.eval.accuracy, 0.9) << fps << " fps";
    EXPECT_EQ(s.eval.sign_flips, 0);
    EXPECT_EQ(s.eval.missed_turn_onsets, 0);
    EXPECT_TRUE(s.result.warnings.empty()) << ::testing::PrintToString(s.result.warnings);
    EXPECT_TRUE(s.result.mounting.estimated);
    EXPECT_NEAR(s.result.mounting.pitch_down_rad, params.mount_pitch_rad, 0.02);
    EXPECT_NEAR(s.result.mounting.roll_rad, params.mount_roll_rad, 0.02);
  }
}

TEST(SyntheticWalk, PaperPresetNeverSaysForwardAndWarns) {
  Scored s = RunWalk(Preset("paper"), testing::WalkParams{});
  const size_t fwd = static_cast<size_t>(Action{Linear::kForward, Angular::kStraight}.Index());
  EXPECT_EQ(s.eval.confusion[fwd][fwd], 0);
  for (const FrameSignals& f : s.result.frames) EXPECT_NE(f.action.linear, Linear::kForward);
  EXPECT_LT(s.eval.accuracy, 0.6);
  EXPECT_FALSE(s.result.warnings.empty());
}

}  // namespace
}  // namespace egonav::motion
