#include "core/dataset/time_gaps.h"

#include <gtest/gtest.h>

#include "dataset_fixtures.h"

namespace egonav::dataset {
namespace {

// Frame k at k / fps, then `shift_s` added from frame `from` on.
Session WithJump(int frames, double fps, size_t from, double shift_s) {
  Session s = testing::MakeSession(frames, fps);
  for (size_t k = from; k < s.frames.size(); ++k) s.frames[k].t_s += shift_s;
  return s;
}

TEST(TimeGaps, AStallIsFoundWithItsLength) {
  const Session s = WithJump(300, 60.0, 120, 0.5);
  const std::vector<TimeGap> gaps = FindTimeGaps(s);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].position, 120u);
  EXPECT_NEAR(gaps[0].gap_s, 0.5 + 1 / 60.0, 3e-4);  // (the fixture jitters its times by 0.1 ms)
  const std::string w = TimeGapWarning(s, gaps);
  EXPECT_NE(w.find("jump 1 time (the largest a step of 0.52 s between frames, to frame 120 at 2.50 s)"), std::string::npos)
      << w;
}

// A phone's variable rate (60 fps dropping to 30, or 30 to 10, in dim light)
// and a hiccup under a fifth of a second are no jump; at 2 fps three steps are.
TEST(TimeGaps, VariableRateIsNoJump) {
  Session s = testing::MakeSession(300, 60.0);
  for (size_t k = 100; k < s.frames.size(); ++k) s.frames[k].t_s = s.frames[99].t_s + (k - 99) / 30.0;
  EXPECT_TRUE(FindTimeGaps(s).empty());
  EXPECT_TRUE(TimeGapWarning(s, {}).empty());
  Session dim = testing::MakeSession(300, 30.0);
  for (size_t k = 100; k < dim.frames.size(); ++k) dim.frames[k].t_s = dim.frames[99].t_s + (k - 99) / 9.5;
  EXPECT_TRUE(FindTimeGaps(dim).empty()) << "30 fps falling to 9.5";
  EXPECT_TRUE(FindTimeGaps(WithJump(300, 60.0, 50, 0.17)).empty()) << "11 frames dropped: a 0.19 s step";
  EXPECT_EQ(FindTimeGaps(WithJump(300, 60.0, 50, 0.19)).size(), 1u);
  EXPECT_TRUE(FindTimeGaps(WithJump(100, 2.0, 50, 0.9)).empty()) << "1.4 s at 2 fps: under 3 steps";
  EXPECT_EQ(FindTimeGaps(WithJump(100, 2.0, 50, 1.1)).size(), 1u);
  EXPECT_TRUE(FindTimeGaps(testing::MakeSession(2, 60.0)).empty());
  EXPECT_EQ(FindTimeGaps(WithJump(3, 60.0, 2, 0.5)).size(), 1u) << "three frames: a jump beside one step";
}

TEST(TimeGaps, EveryJumpIsListedAndTheLargestNamed) {
  Session s = WithJump(600, 60.0, 100, 0.3);
  for (size_t k = 400; k < s.frames.size(); ++k) s.frames[k].t_s += 2.0;
  const std::vector<TimeGap> gaps = FindTimeGaps(s);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps[1].position, 400u);
  EXPECT_NE(TimeGapWarning(s, gaps).find("jump 2 times (the largest a step of 2.02 s between frames, to frame 400"),
            std::string::npos);
}

}  // namespace
}  // namespace egonav::dataset
