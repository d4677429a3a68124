// The 3 x 3 discrete robot actions of SPEC §4.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace egonav::motion {

enum class Linear : int8_t { kBackward = -1, kStop = 0, kForward = 1 };
enum class Angular : int8_t { kRight = -1, kStraight = 0, kLeft = 1 };  // left = positive yaw (z up)

struct Action {
  Linear linear = Linear::kStop;
  Angular angular = Angular::kStraight;

  friend bool operator==(const Action&, const Action&) = default;
  // 0..8, row-major over (forward, stop, backward) x (left, straight, right).
  int Index() const;
  static Action FromIndex(int index);
};

inline constexpr int kNumActions = 9;
std::string ToString(Action action);             // "forward_left", "stop_straight", ...
const char* ToString(Linear linear);             // "forward", "stop", "backward"
Action ActionFromString(const std::string& name);  // throws Error on unknown names

// Robot command for an action: linear in m/s, angular in rad/s.
struct BaseCommand {
  double linear_m_s = 0;
  double angular_rad_s = 0;
};
BaseCommand ToBaseCommand(Action action, double forward_speed_m_s, double turn_rate_rad_s);

}  // namespace egonav::motion
