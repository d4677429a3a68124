#include <gtest/gtest.h>

#include "core/motion/motion_pipeline.h"
#include "core/util/error.h"
#include "tests/motion/action_runs.h"

namespace egonav::motion {
namespace {
using namespace test_actions;

TEST(Discretize, ThresholdsAreStrictAndSigned) {
  MotionOptions o;
  o.forward_threshold = 0.5;
  o.backward_threshold = -0.4;
  o.turn_threshold = 0.3;
  EXPECT_EQ(Discretize(0.51, 0, o, 60), F);
  EXPECT_EQ(Discretize(0.5, 0, o, 60), S);
  EXPECT_EQ(Discretize(-0.41, 0, o, 60), B);
  EXPECT_EQ(Discretize(-0.4, 0, o, 60), S);
  EXPECT_EQ(Discretize(0, 0.31, o, 60), L);
  EXPECT_EQ(Discretize(0.9, -0.31, o, 60), (Action{Linear::kForward, Angular::kRight}));
  EXPECT_EQ(Discretize(-0.9, 0.3, o, 60), B);
}

TEST(Discretize, PerFrameTurnThresholdScalesWithFps) {
  MotionOptions o;
  o.turn_threshold = 0.003;  // rad/frame: 0.18 rad/s at 60 fps, 0.09 at 30 fps
  o.turn_threshold_unit = TurnThresholdUnit::kRadPerFrame;
  EXPECT_EQ(Discretize(0, 0.15, o, 60).angular, Angular::kStraight);
  EXPECT_EQ(Discretize(0, 0.15, o, 30).angular, Angular::kLeft);
}

TEST(DiscretizeTurns, HysteresisHoldsATurnUntilTheReleaseLevel) {
  const Angular kS = Angular::kStraight, kL = Angular::kLeft, kR = Angular::kRight;
  const std::vector<double> w = {0.1, 0.35, 0.25, 0.23, 0.2, 0.25, -0.31, -0.2, 0.0};
  const std::vector<double> start(w.size(), 0.3);
  // Release at 0.75 x 0.3 = 0.225: 0.25 and 0.23 hold the left turn, 0.2 ends it,
  // 0.25 does not restart it; -0.31 starts a right turn that -0.2 ends.
  EXPECT_EQ(DiscretizeTurns(w, start, 0.75), (std::vector<Angular>{kS, kL, kL, kL, kS, kS, kR, kS, kS}));
  // Fraction 1 is the per-frame rule.
  std::vector<Angular> per_frame;
  for (double x : w) per_frame.push_back(DiscretizeTurn(x, 0.3));
  EXPECT_EQ(DiscretizeTurns(w, start, 1.0), per_frame);
}

TEST(DiscretizeTurns, ReleaseFollowsTheThresholdThatStartedTheTurn) {
  // A turn started on the spot (threshold 0.4, release 0.2) continues into
  // frames whose own start threshold is 0.3 while |w| stays above 0.2.
  const std::vector<double> w = {0.45, 0.28, 0.21, 0.19};
  const std::vector<double> start = {0.4, 0.3, 0.3, 0.3};
  EXPECT_EQ(DiscretizeTurns(w, start, 0.5),
            (std::vector<Angular>{Angular::kLeft, Angular::kLeft, Angular::kLeft, Angular::kStraight}));
}


TEST(HoldWalkingTurns, AWalkingTurnGoesOnOverWalkingStraightFramesOnly) {
  constexpr Angular kL = Angular::kLeft, kR = Angular::kRight, kN = Angular::kStraight;
  auto seq = [](std::initializer_list<std::pair<Angular, int>> runs) { return RunsOf<Angular>(runs); };
  auto lin = [](std::initializer_list<std::pair<Linear, int>> runs) { return RunsOf<Linear>(runs); };
  constexpr Linear kF = Linear::kForward, kS = Linear::kStop, kB = Linear::kBackward;
  // A veer while walking: held 4 more frames.
  EXPECT_EQ(HoldWalkingTurns(seq({{kN, 5}, {kL, 5}, {kN, 10}}), lin({{kF, 20}}), 4), seq({{kN, 5}, {kL, 9}, {kN, 6}}));
  // Never into a stop, nor into the next turn, and a stop's turn is not held.
  EXPECT_EQ(HoldWalkingTurns(seq({{kN, 5}, {kL, 5}, {kN, 10}}), lin({{kF, 12}, {kS, 8}}), 4),
            seq({{kN, 5}, {kL, 7}, {kN, 8}}));
  EXPECT_EQ(HoldWalkingTurns(seq({{kL, 5}, {kN, 2}, {kR, 5}}), lin({{kF, 12}}), 4), seq({{kL, 7}, {kR, 5}}));
  EXPECT_EQ(HoldWalkingTurns(seq({{kL, 5}, {kN, 5}}), lin({{kS, 10}}), 4), seq({{kL, 5}, {kN, 5}}));
  // Backward steps walk too; 0 frames and the end of the sequence are fine.
  EXPECT_EQ(HoldWalkingTurns(seq({{kR, 3}, {kN, 2}}), lin({{kB, 5}}), 4), seq({{kR, 5}}));
  EXPECT_EQ(HoldWalkingTurns(seq({{kR, 3}, {kN, 2}}), lin({{kB, 5}}), 0), seq({{kR, 3}, {kN, 2}}));
  EXPECT_THROW(HoldWalkingTurns(seq({{kR, 3}}), lin({{kB, 2}}), 1), Error);
}

TEST(ModeFilter, ShortRunsTakeThePrecedingAction) {
  EXPECT_EQ(ModeFilter(Runs({{F, 20}, {L, 5}, {F, 20}}), 12), Runs({{F, 45}}));
  // Two short runs in a row both take the preceding long one.
  EXPECT_EQ(ModeFilter(Runs({{S, 15}, {F, 3}, {L, 4}, {F, 15}}), 12), Runs({{S, 22}, {F, 15}}));
  // A run of exactly min_run survives.
  EXPECT_EQ(ModeFilter(Runs({{S, 15}, {F, 12}, {S, 1}}), 12), Runs({{S, 15}, {F, 13}}));
}

TEST(ModeFilter, LeadingShortRunsTakeTheFollowingLongRun) {
  EXPECT_EQ(ModeFilter(Runs({{L, 3}, {S, 2}, {F, 20}, {B, 2}}), 12), Runs({{F, 27}}));
  // No long run at all: the longest wins.
  EXPECT_EQ(ModeFilter(Runs({{L, 3}, {F, 5}, {S, 2}}), 12), Runs({{F, 10}}));
  EXPECT_EQ(ModeFilter({}, 12), std::vector<Action>{});
  EXPECT_EQ(ModeFilter(Runs({{L, 3}, {F, 5}}), 1), Runs({{L, 3}, {F, 5}}));
}

}  // namespace
}  // namespace egonav::motion
