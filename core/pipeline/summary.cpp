#include "core/pipeline/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace egonav::pipeline {

namespace {
nlohmann::json MountingJson(const dataset::Session& session) {
  constexpr double kDeg = 180 / std::numbers::pi;
  const motion::Mounting& m = session.mounting;
  return {{"pitch_down_deg", m.pitch_down_rad * kDeg},
          {"roll_deg", m.roll_rad * kDeg},
          {"estimated", m.estimated},
          {"source", dataset::ToString(dataset::MountingSourceOf(session))}};
}

std::string DescribeMountingSource(const std::string& source) {
  const std::optional<dataset::MountingSource> known = dataset::MountingSourceFromString(source);
  return known ? dataset::Describe(*known) : source;
}
}  // namespace

nlohmann::json SessionSummary(const dataset::Session& session) {
  nlohmann::json status = nlohmann::json::object();
  for (vo::FrameStatus s : {vo::FrameStatus::kOk, vo::FrameStatus::kLowParallax,
                            vo::FrameStatus::kPureRotation, vo::FrameStatus::kStationary,
                            vo::FrameStatus::kFailed})
    status[vo::ToString(s)] = 0;
  for (const auto& f : session.frames) status[vo::ToString(f.vo.status)] = status[vo::ToString(f.vo.status)].get<int64_t>() + 1;

  nlohmann::json actions = nlohmann::json::object();
  for (int i = 0; i < motion::kNumActions; ++i) actions[motion::ToString(motion::Action::FromIndex(i))] = 0;
  for (motion::Action a : session.FinalActions())
    actions[motion::ToString(a)] = actions[motion::ToString(a)].get<int64_t>() + 1;

  double duration = session.frames.empty() ? 0.0 : session.frames.back().t_s - session.frames.front().t_s;
  return {{"source", session.source.path},
          {"frames", session.frames.size()},
          {"duration_s", duration},
          {"fps", session.source.fps},
          {"preset", session.motion.name},
          {"features", session.extractor.type + "+" + session.matcher.type},
          {"vo_status_frames", status},
          {"action_frames", actions},
          {"episodes", session.episodes.size()},
          {"corrections", session.corrections.size()},
          {"mounting", MountingJson(session)},
          {"gaze_off_path_median_deg", std::isfinite(session.gaze_off_path_median_deg)
                                           ? nlohmann::json(session.gaze_off_path_median_deg)
                                           : nlohmann::json(nullptr)},
          {"warnings", session.warnings}};
}

std::string FormatSummary(const nlohmann::json& s) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s: %lld frames, %.1f s at %.2f fps, %s, preset '%s'\n",
                s["source"].get<std::string>().c_str(), static_cast<long long>(s["frames"].get<int64_t>()),
                s["duration_s"].get<double>(), s["fps"].get<double>(),
                s["features"].get<std::string>().c_str(), s["preset"].get<std::string>().c_str());
  out += buf;
  // A preset read from a file keeps the name inside it, which for an edited
  // copy of a bundled preset is the original's: say which file it was.
  if (s.contains("preset_file") && s["preset_file"].is_string())
    out += "  preset read from " + s["preset_file"].get<std::string>() + "\n";
  double n = std::max<double>(1.0, s["frames"].get<double>());
  out += "  VO status:";
  for (auto& [name, count] : s["vo_status_frames"].items()) {
    std::snprintf(buf, sizeof(buf), " %s %.1f%%", name.c_str(), 100.0 * count.get<double>() / n);
    out += buf;
  }
  out += "\n  actions:  ";
  for (auto& [name, count] : s["action_frames"].items()) {
    if (count.get<int64_t>() == 0) continue;
    std::snprintf(buf, sizeof(buf), " %s %.1f%%", name.c_str(), 100.0 * count.get<double>() / n);
    out += buf;
  }
  out += "\n";
  if (s.contains("mounting") && s["mounting"].is_object()) {
    const nlohmann::json& m = s["mounting"];
    std::snprintf(buf, sizeof(buf), "  camera mounting: pitch %.1f deg down, roll %+.1f deg (+ = right side down), %s\n",
                  m["pitch_down_deg"].get<double>(), m["roll_deg"].get<double>(),
                  DescribeMountingSource(m["source"].get<std::string>()).c_str());
    out += buf;
  }
  if (s.contains("gaze_off_path_median_deg") && s["gaze_off_path_median_deg"].is_number()) {
    std::snprintf(buf, sizeof(buf), "  camera off its path while walking: median %.1f deg\n",
                  s["gaze_off_path_median_deg"].get<double>());
    out += buf;
  }
  return out;
}

}  // namespace egonav::pipeline
