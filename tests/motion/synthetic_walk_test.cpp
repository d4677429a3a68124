// The realistic check of SPEC §7: a synthetic head-worn walk with perfect
// poses through the whole motion stage, scored against the intent labels.
#include <cmath>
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

// The same walk filmed at 30 and at 60 fps: the filtered signals, compared
// at the same instants, differ by this RMS (v and w summed).
double SignalDifferenceAcrossRates(const MotionOptions& options) {
  testing::WalkParams p60, p30;
  p30.fps = 30;
  auto at = [&](const testing::WalkParams& p) {
    return RunMotionPipeline(geometry::RelativeMotionsFromPoses(testing::GenerateWalk(testing::StandardScenario(), p).poses),
                             options, p.fps);
  };
  const MotionResult r60 = at(p60), r30 = at(p30);
  double sum = 0;
  size_t n = 0;
  for (size_t k = 0; k < r30.frames.size() && 2 * k < r60.frames.size(); ++k, ++n) {
    const FrameSignals &a = r30.frames[k], &b = r60.frames[2 * k];
    sum += (a.v_filtered - b.v_filtered) * (a.v_filtered - b.v_filtered) +
           (a.w_filtered - b.w_filtered) * (a.w_filtered - b.w_filtered);
  }
  return std::sqrt(sum / static_cast<double>(n));
}

// The default preset's frame counts are given for 60 fps and rescaled at other
// rates (frame_counts_fps), so a label means the same seconds at any rate.
TEST(SyntheticWalk, FilteredSignalsDoNotDependOnTheFrameRate) {
  MotionOptions options = Preset("default");
  ASSERT_EQ(options.frame_counts_fps, 60);
  const double rescaled = SignalDifferenceAcrossRates(options);
  options.frame_counts_fps = 0;
  const double as_given = SignalDifferenceAcrossRates(options);
  std::cout << "RMS difference 30 vs 60 fps: rescaled " << rescaled << ", as given " << as_given << "\n";
  EXPECT_LT(rescaled, 0.25 * as_given);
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
