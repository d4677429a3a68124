#include "core/motion/action.h"

#include "core/util/error.h"

namespace egonav::motion {
namespace {
// Row / column of the 3 x 3 table: (forward, stop, backward) x (left, straight, right).
int Row(Linear l) { return 1 - static_cast<int>(l); }
int Col(Angular a) { return 1 - static_cast<int>(a); }
constexpr const char* kLinearNames[3] = {"forward", "stop", "backward"};
constexpr const char* kAngularNames[3] = {"left", "straight", "right"};
}  // namespace

int Action::Index() const { return Row(linear) * 3 + Col(angular); }

Action Action::FromIndex(int index) {
  if (index < 0 || index >= kNumActions)
    throw Error("action", "", "index " + std::to_string(index) + " is outside 0..8");
  return {static_cast<Linear>(1 - index / 3), static_cast<Angular>(1 - index % 3)};
}

std::string ToString(Action action) {
  return std::string(ToString(action.linear)) + "_" + kAngularNames[Col(action.angular)];
}

const char* ToString(Linear linear) { return kLinearNames[Row(linear)]; }

Action ActionFromString(const std::string& name) {
  for (int i = 0; i < kNumActions; ++i)
    if (ToString(Action::FromIndex(i)) == name) return Action::FromIndex(i);
  throw Error("action", "", "unknown action '" + name +
                                "' (expected e.g. forward_left, stop_straight, backward_right)");
}

BaseCommand ToBaseCommand(Action action, double forward_speed_m_s, double turn_rate_rad_s) {
  return {static_cast<int>(action.linear) * forward_speed_m_s,
          static_cast<int>(action.angular) * turn_rate_rad_s};
}

}  // namespace egonav::motion
