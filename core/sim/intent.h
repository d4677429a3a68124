// The walker's scripted intents: what the simulated person's BODY does. The
// camera (head or phone) moves on top of this with bob, sway and a wandering
// gaze; the ground-truth actions are made from the body alone.
//
//   IntentScript script = {{Intent::kStop, 1.0}, {Intent::kWalk, 3.0},
//                          {Intent::kTurnLeft, 2.0}, {Intent::kStepBack, 1.0}};
//   nlohmann::json j = ScriptToJson(script);   // [{"intent": "walk", "duration_s": 3.0}, ...]
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace egonav::sim {

enum class Intent {
  kStop,       // stand still
  kWalk,       // walk straight ahead at the walking speed
  kTurnLeft,   // turn in place, counter-clockwise seen from above (positive yaw, z up)
  kTurnRight,  // turn in place, clockwise
  kVeerLeft,   // keep walking while turning left at the veer rate
  kVeerRight,  // keep walking while turning right
  kStepBack,   // walk backwards slowly
};

std::string ToString(Intent intent);  // "stop", "walk", "turn_left", "turn_right", "veer_left", ...
// Throws Error naming `where` for an unknown name.
Intent IntentFromString(const std::string& name, const std::string& where);

struct IntentSegment {
  Intent intent = Intent::kStop;
  double duration_s = 1.0;  // how long the intent is commanded, seconds (> 0)
};
using IntentScript = std::vector<IntentSegment>;

double ScriptDuration(const IntentScript& script);  // seconds

nlohmann::json ScriptToJson(const IntentScript& script);
// Accepts the array written by ScriptToJson; errors name `where` and the index.
IntentScript ScriptFromJson(const nlohmann::json& j, const std::string& where);

}  // namespace egonav::sim
