// A synthetic head-worn walk with known intent labels, for the motion tests:
// a body moving on the floor (x forward, y left, z up), a head on top with
// vertical bob, pitch nod and a wandering gaze yaw, and a camera mounted on the
// head with a known pitch/roll (as geometry::RobotFromCamera takes them),
// 10 cm in front of the neck so that turning the head also moves the camera.
#pragma once

#include <vector>

#include "core/geometry/tum.h"
#include "core/motion/action.h"

namespace egonav::motion::testing {

struct WalkPhase {
  Action intent;
  double duration_s = 0;
  double speed_m_s = 0;       // body speed along its heading (negative = backward)
  double yaw_rate_rad_s = 0;  // body turn rate (+ = left)
};

struct WalkParams {
  double fps = 60;
  double mount_pitch_rad = -0.15;  // RobotFromCamera arguments
  double mount_roll_rad = 0.04;
  double bob_std_m = 0.03;          // vertical head bob at full walking speed
  double bob_hz = 2.0;
  double nod_amplitude_deg = 1.5;   // head pitch oscillation at the bob frequency
  double gaze_amplitude_deg = 25;   // head yaw relative to the body while walking
  double reference_speed_m_s = 0.65;
  double accel_m_s2 = 3.0;          // body speed ramps
  double yaw_accel_rad_s2 = 4.0;    // body turn-rate ramps
  double camera_ahead_of_neck_m = 0.1;
};

struct SyntheticWalk {
  std::vector<geometry::TimedPose> poses;  // world_from_cam per frame
  std::vector<Action> intent;              // per frame
};

SyntheticWalk GenerateWalk(const std::vector<WalkPhase>& phases, const WalkParams& params);

// The scenario of the realistic test: stand, walk 8 s at 0.65 m/s, stop, turn
// 90 deg left in place at 0.8 rad/s, stop, a backward step, stop, walk 5 s, stop.
std::vector<WalkPhase> StandardScenario();

}  // namespace egonav::motion::testing
