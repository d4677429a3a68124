// The head-worn preset against the default on the simulator's head-worn
// walks, from exact poses: only the labelling method is measured (VO's share
// of the error is in bench/tune_preset.cpp --oracle).
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/geometry/relative_motion.h"
#include "core/motion/label_eval.h"
#include "core/motion/motion_pipeline.h"
#include "core/sim/walker.h"
#include "tests/test_support.h"

namespace egonav::sim {
namespace {

constexpr double kFps = 60.0, kDurationS = 30.0;

motion::MotionOptions Preset(const std::string& name) {
  return motion::LoadMotionPreset((testing::SourceDir() / "assets" / "presets" / (name + ".json")).string());
}

// Mean per-frame accuracy of a preset over head-worn walks of these seeds.
double MeanAccuracy(const motion::MotionOptions& preset, const std::vector<uint64_t>& seeds) {
  WalkerOptions options;
  options.style = CameraStyle::kHead;
  double sum = 0;
  for (uint64_t seed : seeds) {
    std::vector<WalkFrame> frames =
        SimulateWalker(RandomIntentScript(kDurationS, seed, options), options, kFps, kDurationS, seed);
    std::vector<geometry::TimedPose> poses;
    std::vector<motion::Action> truth;
    for (const WalkFrame& f : frames) {
      poses.push_back({f.t_s, f.world_from_cam});
      truth.push_back(f.action);
    }
    std::vector<geometry::RelativeMotion> motions = geometry::RelativeMotionsFromPoses(poses);
    // The speed gate's proxy (VO's image-motion rate) in any unit: the gate
    // compares it with the walk's own pace.
    for (size_t k = 1; k < motions.size(); ++k)
      if (!motions[k].stationary)
        motions[k].parallax_rate_px_s =
            (poses[k].world_from_cam.translation() - poses[k - 1].world_from_cam.translation()).norm() /
            motions[k].dt_s;
    motion::MotionResult r = motion::RunMotionPipeline(motions, preset, kFps);
    std::vector<motion::Action> labels;
    for (const motion::FrameSignals& s : r.frames) labels.push_back(s.action);
    const motion::LabelEvaluation e = motion::EvaluateLabels(labels, truth);
    std::cout << preset.name << " seed " << seed << ": " << 100 * e.accuracy << " %, sign flips " << e.sign_flips
              << "\n";
    EXPECT_EQ(e.sign_flips, 0) << preset.name << " seed " << seed;
    sum += e.accuracy;
  }
  return sum / static_cast<double>(seeds.size());
}

// A head looks up to ~70 deg off the path while walking straight on: the
// default preset (made for a phone held ahead of the body) calls much of
// that walk a stop or a veer; the head-worn preset takes the body's heading
// from the path.
TEST(HeadWornLabels, TheHeadWornPresetBeatsTheDefaultOnHeadWornWalks) {
  const std::vector<uint64_t> seeds = {5, 7, 8, 9, 10, 11, 21, 22, 23, 24};
  const double head_worn = MeanAccuracy(Preset("head-worn"), seeds);
  const double fallback = MeanAccuracy(Preset("default"), seeds);
  std::cout << "head-worn " << 100 * head_worn << " %, default " << 100 * fallback << " %\n";
  EXPECT_GT(head_worn, fallback + 0.04);
  EXPECT_GT(head_worn, 0.75);
}

}  // namespace
}  // namespace egonav::sim
