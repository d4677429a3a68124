#include "core/sim/intent.h"

#include <cmath>

#include "core/util/error.h"
#include "core/util/json_io.h"

namespace egonav::sim {

namespace {
struct IntentName {
  Intent intent;
  const char* name;
};
constexpr IntentName kNames[] = {
    {Intent::kStop, "stop"},           {Intent::kWalk, "walk"},
    {Intent::kTurnLeft, "turn_left"},  {Intent::kTurnRight, "turn_right"},
    {Intent::kVeerLeft, "veer_left"},  {Intent::kVeerRight, "veer_right"},
    {Intent::kStepBack, "step_back"},
};
}  // namespace

std::string ToString(Intent intent) {
  for (const IntentName& n : kNames)
    if (n.intent == intent) return n.name;
  return "unknown";
}

Intent IntentFromString(const std::string& name, const std::string& where) {
  for (const IntentName& n : kNames)
    if (name == n.name) return n.intent;
  throw Error("walk script", where,
              "unknown intent '" + name +
                  "' (expected stop, walk, turn_left, turn_right, veer_left, veer_right, step_back)");
}

double ScriptDuration(const IntentScript& script) {
  double total = 0;
  for (const IntentSegment& s : script) total += s.duration_s;
  return total;
}

nlohmann::json ScriptToJson(const IntentScript& script) {
  nlohmann::json j = nlohmann::json::array();
  for (const IntentSegment& s : script)
    j.push_back({{"intent", ToString(s.intent)}, {"duration_s", s.duration_s}});
  return j;
}

IntentScript ScriptFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array()) throw Error("walk script", where, "the script must be a JSON array");
  IntentScript script;
  for (size_t i = 0; i < j.size(); ++i) {
    std::string prefix = "script[" + std::to_string(i) + "].";
    JsonFields f(j[i], "walk script", where, prefix);
    IntentSegment s;
    s.intent = IntentFromString(f.Required<std::string>("intent"), where + ": " + prefix + "intent");
    s.duration_s = f.Required<double>("duration_s");
    if (!(s.duration_s > 0) || !std::isfinite(s.duration_s))
      f.Fail("duration_s", "must be a positive number of seconds");
    f.RejectUnknown();
    script.push_back(s);
  }
  return script;
}

}  // namespace egonav::sim
