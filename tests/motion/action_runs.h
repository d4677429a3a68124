// Label sequences for motion tests: named actions and runs of them.
//   auto gt = Runs({{S, 10}, {F, 20}, {L, 10}});   // 10 stop, 20 forward, 10 turning left on the spot
#pragma once

#include <initializer_list>
#include <utility>
#include <vector>

#include "core/motion/action.h"

namespace egonav::motion::test_actions {
inline const Action F{Linear::kForward, Angular::kStraight};
inline const Action S{Linear::kStop, Angular::kStraight};
inline const Action L{Linear::kStop, Angular::kLeft};   // turning left on the spot
inline const Action R{Linear::kStop, Angular::kRight};  // turning right on the spot
inline const Action B{Linear::kBackward, Angular::kStraight};
inline const Action FL{Linear::kForward, Angular::kLeft};

// Runs of any label part: RunsOf<Angular>({{Angular::kLeft, 5}, {Angular::kStraight, 3}}).
template <typename T>
std::vector<T> RunsOf(std::initializer_list<std::pair<T, int>> runs) {
  std::vector<T> out;
  for (auto [a, n] : runs) out.insert(out.end(), static_cast<size_t>(n), a);
  return out;
}
inline std::vector<Action> Runs(std::initializer_list<std::pair<Action, int>> runs) { return RunsOf<Action>(runs); }
}  // namespace egonav::motion::test_actions
