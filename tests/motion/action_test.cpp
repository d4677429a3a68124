#include <set>

#include <gtest/gtest.h>

#include "core/motion/action.h"
#include "core/util/error.h"

namespace egonav::motion {
namespace {

TEST(Action, IndexIsRowMajorForwardStopBackwardTimesLeftStraightRight) {
  EXPECT_EQ((Action{Linear::kForward, Angular::kLeft}).Index(), 0);
  EXPECT_EQ((Action{Linear::kForward, Angular::kRight}).Index(), 2);
  EXPECT_EQ((Action{Linear::kStop, Angular::kStraight}).Index(), 4);
  EXPECT_EQ((Action{Linear::kBackward, Angular::kLeft}).Index(), 6);
  EXPECT_EQ((Action{Linear::kBackward, Angular::kRight}).Index(), 8);
  std::set<std::string> names;
  for (int i = 0; i < kNumActions; ++i) {
    Action a = Action::FromIndex(i);
    EXPECT_EQ(a.Index(), i);
    EXPECT_EQ(ActionFromString(ToString(a)), a);
    names.insert(ToString(a));
  }
  EXPECT_EQ(names.size(), 9u);
  EXPECT_EQ(ToString(Action::FromIndex(0)), "forward_left");
  EXPECT_EQ(ToString(Action{}), "stop_straight");
  EXPECT_EQ(ToString(Action::FromIndex(8)), "backward_right");
}

TEST(Action, BadNamesAndIndicesThrow) {
  EXPECT_THROW(ActionFromString("forwards_left"), Error);
  EXPECT_THROW(ActionFromString(""), Error);
  EXPECT_THROW(Action::FromIndex(9), Error);
  EXPECT_THROW(Action::FromIndex(-1), Error);
}

TEST(Action, BaseCommandUsesSignsAndRobotRates) {
  BaseCommand c = ToBaseCommand({Linear::kBackward, Angular::kLeft}, 0.2, 0.4);
  EXPECT_DOUBLE_EQ(c.linear_m_s, -0.2);
  EXPECT_DOUBLE_EQ(c.angular_rad_s, 0.4);
  c = ToBaseCommand({Linear::kForward, Angular::kRight}, 0.2, 0.4);
  EXPECT_DOUBLE_EQ(c.linear_m_s, 0.2);
  EXPECT_DOUBLE_EQ(c.angular_rad_s, -0.4);
}

}  // namespace
}  // namespace egonav::motion
