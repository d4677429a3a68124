#include <random>

#include <gtest/gtest.h>

#include "core/dataset/session.h"
#include "core/util/error.h"
#include "dataset_fixtures.h"

namespace egonav::dataset {
namespace {

using motion::Action;
using motion::Angular;
using motion::Linear;

// Reference: the last correction covering the frame, else the automatic label.
Action BruteForce(const Session& s, size_t position) {
  for (size_t c = s.corrections.size(); c-- > 0;)
    if (s.corrections[c].range.Contains(s.frames[position].index)) return s.corrections[c].action;
  return s.frames[position].signals.action;
}

TEST(Labels, LastCorrectionWins) {
  Session s = testing::MakeSession(90);  // corrections [40,50) backward_right, then [45,47) stop_left
  EXPECT_EQ(s.FinalAction(10), (Action{Linear::kForward, Angular::kStraight}));
  EXPECT_EQ(s.SourceOf(10), LabelSource::kAutomatic);
  EXPECT_EQ(s.FinalAction(40), (Action{Linear::kBackward, Angular::kRight}));
  EXPECT_EQ(s.FinalAction(45), (Action{Linear::kStop, Angular::kLeft}));
  EXPECT_EQ(s.FinalAction(46), (Action{Linear::kStop, Angular::kLeft}));
  EXPECT_EQ(s.FinalAction(47), (Action{Linear::kBackward, Angular::kRight}));
  EXPECT_EQ(s.FinalAction(50), (Action{Linear::kForward, Angular::kLeft}));
  EXPECT_EQ(s.SourceOf(49), LabelSource::kManual);
  EXPECT_EQ(s.SourceOf(50), LabelSource::kAutomatic);
  EXPECT_THROW(s.FinalAction(90), Error);
  EXPECT_THROW(s.SourceOf(-1), Error);
  EXPECT_STREQ(ToString(LabelSource::kManual), "manual");
}

TEST(Labels, FinalActionsMatchBruteForceOnRandomCorrections) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    Session s = testing::MakeSession(300);
    if (trial % 2) {  // non-contiguous frame indices (a gap and an offset start)
      for (auto& f : s.frames) f.index = f.index < 100 ? f.index + 5 : f.index + 50;
      s.episodes.clear();
    }
    std::uniform_int_distribution<int> frame(-20, 380), len(1, 120), action(0, motion::kNumActions - 1);
    s.corrections.clear();
    for (int c = 0; c < 40; ++c) {
      int b = frame(rng);
      s.corrections.push_back({{std::max(0, b), std::max(0, b) + len(rng)}, Action::FromIndex(action(rng))});
    }
    std::vector<Action> all = s.FinalActions();
    std::vector<LabelSource> sources = s.FinalSources();
    ASSERT_EQ(all.size(), s.frames.size());
    for (size_t p = 0; p < s.frames.size(); ++p) {
      ASSERT_EQ(all[p], BruteForce(s, p)) << "trial " << trial << " frame " << s.frames[p].index;
      ASSERT_EQ(all[p], s.FinalAction(s.frames[p].index));
      ASSERT_EQ(sources[p], s.SourceOf(s.frames[p].index));
    }
  }
}

TEST(Labels, FramePositionAndSpan) {
  Session s = testing::MakeSession(10);
  EXPECT_EQ(s.FramePosition(3), 3u);
  EXPECT_FALSE(s.FramePosition(10).has_value());
  for (auto& f : s.frames) f.index = f.index * 2 + 100;
  EXPECT_EQ(s.FramePosition(104), 2u);
  EXPECT_FALSE(s.FramePosition(105).has_value());
  EXPECT_EQ(s.FrameSpan(), (FrameRange{100, 119}));
  EXPECT_EQ(Session().FrameSpan(), (FrameRange{0, 0}));
}

TEST(Labels, RecomputeReplacesAutomaticLayerAndKeepsCorrections) {
  const int n = 240;
  Session s = testing::MakeSession(n);
  // A camera walking straight ahead for the first half, then turning left on the spot.
  for (int k = 0; k < n; ++k) {
    auto& m = s.frames[k].motion;
    m.t_s = s.frames[k].t_s;
    m.dt_s = k == 0 ? 0 : 1.0 / 60;
    m.rotation_valid = k > 0;
    m.translation_valid = k > 0 && k < n / 2;
    m.stationary = false;
    m.direction_in_prev = k < n / 2 ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d::Zero();
    // Left turn = positive rotation about camera -y (relative_motion.h), 0.8 rad/s.
    m.prev_R_curr = k < n / 2 ? Eigen::Matrix3d::Identity()
                              : Eigen::AngleAxisd(0.8 / 60, -Eigen::Vector3d::UnitY()).toRotationMatrix();
  }
  s.motion = motion::MotionOptions();
  s.motion.estimate_mounting = false;
  const auto corrections = s.corrections;
  RecomputeAutomaticLabels(s);
  EXPECT_EQ(s.corrections, corrections);
  EXPECT_EQ(s.frames[n / 4].signals.action, (Action{Linear::kForward, Angular::kStraight}));
  EXPECT_EQ(s.frames[n - 20].signals.action.angular, Angular::kLeft);
  // The vo warning stays; stale motion warnings are replaced.
  EXPECT_NE(std::find(s.warnings.begin(), s.warnings.end(), "vo: 3 frames failed"), s.warnings.end());
  EXPECT_EQ(std::find(s.warnings.begin(), s.warnings.end(), "motion: forward threshold is high"), s.warnings.end());
  for (const std::string& w : s.warnings)
    if (w != "vo: 3 frames failed") EXPECT_EQ(w.rfind(kMotionWarningPrefix, 0), 0u) << w;
  // Corrections still win over the recomputed layer.
  EXPECT_EQ(s.FinalAction(n / 2), (Action{Linear::kStop, Angular::kLeft}));
}

}  // namespace
}  // namespace egonav::dataset
