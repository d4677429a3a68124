#include "core/motion/motion_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/util/json_io.h"

namespace egonav::motion {
namespace {
constexpr const char* kWhat = "motion options";

[[noreturn]] void Fail(const std::string& field, const std::string& problem) {
  throw Error(kWhat, "", "field '" + field + "' " + problem);
}

void RequireFinite(const std::string& field, double value) {
  if (!std::isfinite(value)) Fail(field, "must be a finite number");
}

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

template <typename Enum, size_t N>
Enum EnumFromString(JsonFields& f, const std::string& key, Enum current,
                    const std::pair<Enum, const char*> (&names)[N]) {
  std::string text = ToString(current);
  f.Optional(key, text);
  std::string allowed;
  for (const auto& [value, name] : names) {
    if (text == name) return value;
    allowed += std::string(allowed.empty() ? "" : ", ") + name;
  }
  f.Fail(key, "has unknown value '" + text + "' (expected one of: " + allowed + ")");
}

constexpr std::pair<ForwardSignal, const char*> kForwardSignals[] = {
    {ForwardSignal::kCosine, "cosine"},
    {ForwardSignal::kUnitTranslationPerSecond, "unit_translation_per_second"}};
constexpr std::pair<TurnThresholdUnit, const char*> kTurnUnits[] = {
    {TurnThresholdUnit::kRadPerSecond, "rad_per_s"}, {TurnThresholdUnit::kRadPerFrame, "rad_per_frame"}};
constexpr std::pair<YawSource, const char*> kYawSources[] = {{YawSource::kCamera, "camera"},
                                                              {YawSource::kPath, "path"}};
constexpr std::pair<Smoother, const char*> kSmoothers[] = {
    {Smoother::kKalman, "kalman"}, {Smoother::kRts, "rts"}, {Smoother::kNone, "none"}};
}  // namespace

const char* ToString(ForwardSignal s) {
  return s == ForwardSignal::kCosine ? "cosine" : "unit_translation_per_second";
}
const char* ToString(TurnThresholdUnit u) {
  return u == TurnThresholdUnit::kRadPerSecond ? "rad_per_s" : "rad_per_frame";
}
const char* ToString(Smoother s) {
  switch (s) {
    case Smoother::kKalman: return "kalman";
    case Smoother::kRts: return "rts";
    case Smoother::kNone: return "none";
  }
  return "none";
}
const char* ToString(YawSource s) { return s == YawSource::kCamera ? "camera" : "path"; }
const char* VUnit(ForwardSignal s) {
  return s == ForwardSignal::kCosine ? "cosine" : "unit_translations_per_s";
}

void MotionOptions::Check() const {
  if (name.empty()) Fail("name", "must not be empty");
  for (auto [field, value] :
       {std::pair<const char*, double>{"cosine_min_horizontal_norm", cosine_min_horizontal_norm},
        {"cosine_gaze_tolerance_deg", cosine_gaze_tolerance_deg},
        {"mounting_pitch_down_deg", mounting_pitch_down_deg},
        {"mounting_roll_deg", mounting_roll_deg},
        {"path_window_s", path_window_s},
        {"in_place_window_s", in_place_window_s},
        {"in_place_turn_threshold_rad_s", in_place_turn_threshold_rad_s},
        {"stop_turn_min_deg", stop_turn_min_deg},
        {"stop_turn_max_sweep_deg", stop_turn_max_sweep_deg},
        {"v_clip_min", v_clip_min},
        {"v_clip_max", v_clip_max},
        {"w_clip_min_rad_s", w_clip_min_rad_s},
        {"w_clip_max_rad_s", w_clip_max_rad_s},
        {"kalman_q", kalman_q},
        {"kalman_r", kalman_r},
        {"forward_threshold", forward_threshold},
        {"backward_threshold", backward_threshold},
        {"turn_threshold", turn_threshold},
        {"turn_release_fraction", turn_release_fraction},
        {"walking_turn_hold_s", walking_turn_hold_s},
        {"forward_speed_m_s", forward_speed_m_s},
        {"turn_rate_rad_s", turn_rate_rad_s}})
    RequireFinite(field, value);
  if (!(cosine_min_horizontal_norm > 0 && cosine_min_horizontal_norm <= 1))
    Fail("cosine_min_horizontal_norm", "must be in (0, 1]");
  if (!(cosine_gaze_tolerance_deg >= 0 && cosine_gaze_tolerance_deg <= 85))
    Fail("cosine_gaze_tolerance_deg", "must be in [0, 85] degrees (0 = the plain cosine)");
  if (!(speed_gate_pace_quantile > 0 && speed_gate_pace_quantile < 1))
    Fail("speed_gate_pace_quantile", "must be in (0, 1) (0.5 = the median)");
  if (std::abs(mounting_pitch_down_deg) > 90) Fail("mounting_pitch_down_deg", "must be in [-90, 90]");
  if (std::abs(mounting_roll_deg) > 180) Fail("mounting_roll_deg", "must be in [-180, 180]");
  if (!(path_window_s > 0 && path_window_s <= 10)) Fail("path_window_s", "must be in (0, 10] seconds");
  if (path_end_samples < 1) Fail("path_end_samples", "must be >= 1");
  if (!(path_camera_weight >= 0 && path_camera_weight <= 1)) Fail("path_camera_weight", "must be in [0, 1]");
  if (!(in_place_window_s >= 0 && in_place_window_s <= 10))
    Fail("in_place_window_s", "must be in [0, 10] seconds (0 = per-step camera yaw rate)");
  if (!(in_place_turn_threshold_rad_s >= 0)) Fail("in_place_turn_threshold_rad_s", "must be >= 0 (0 = turn_threshold)");
  if (!(stop_turn_min_deg >= 0 && stop_turn_min_deg <= 180))
    Fail("stop_turn_min_deg", "must be in [0, 180] degrees (0 = off)");
  if (!(stop_turn_max_sweep_deg > 0 && stop_turn_max_sweep_deg <= 360))
    Fail("stop_turn_max_sweep_deg", "must be in (0, 360] degrees");
  if (!(v_clip_min < v_clip_max)) Fail("v_clip_min", "must be smaller than v_clip_max");
  if (!(w_clip_min_rad_s < w_clip_max_rad_s))
    Fail("w_clip_min_rad_s", "must be smaller than w_clip_max_rad_s");
  if (median_window_frames < 1 || median_window_frames % 2 == 0)
    Fail("median_window_frames", "must be an odd number >= 1 (1 = off)");
  if (!(kalman_q > 0)) Fail("kalman_q", "must be > 0");
  if (!(kalman_r > 0)) Fail("kalman_r", "must be > 0");
  if (!(backward_threshold < forward_threshold))
    Fail("backward_threshold", "must be smaller than forward_threshold");
  if (!(turn_threshold >= 0)) Fail("turn_threshold", "must be >= 0");
  if (!(turn_release_fraction > 0 && turn_release_fraction <= 1))
    Fail("turn_release_fraction", "must be in (0, 1] (1 = no hysteresis)");
  if (!(walking_turn_hold_s >= 0 && walking_turn_hold_s <= 5))
    Fail("walking_turn_hold_s", "must be in [0, 5] seconds (0 = off)");
  if (min_run_frames < 1) Fail("min_run_frames", "must be >= 1 (1 = off)");
  if (!(frame_counts_fps >= 0 && frame_counts_fps <= 1000))
    Fail("frame_counts_fps", "must be in [0, 1000] frames per second (0 = frame counts as given at every rate)");
  if (!(forward_speed_m_s >= 0)) Fail("forward_speed_m_s", "must be >= 0");
  if (!(turn_rate_rad_s >= 0)) Fail("turn_rate_rad_s", "must be >= 0");
}

bool SameFrameRate(double a_fps, double b_fps) { return std::abs(a_fps - b_fps) <= 1e-6 * std::max(a_fps, b_fps); }

MotionOptions ScaledToFrameRate(MotionOptions o, double fps) {
  if (!(o.frame_counts_fps > 0) || !(fps > 0) || SameFrameRate(fps, o.frame_counts_fps)) return o;
  const double ratio = fps / o.frame_counts_fps;
  const int half_width = (o.median_window_frames - 1) / 2;
  o.median_window_frames = 2 * static_cast<int>(std::lround(half_width * ratio)) + 1;
  o.min_run_frames = std::max(1, static_cast<int>(std::lround(o.min_run_frames * ratio)));
  o.kalman_q /= ratio * ratio;
  o.frame_counts_fps = fps;
  return o;
}

double MotionOptions::TurnThresholdRadPerSecond(double fps) const {
  return turn_threshold_unit == TurnThresholdUnit::kRadPerSecond ? turn_threshold
                                                                 : turn_threshold * fps;
}

double MotionOptions::TurnThresholdRadPerSecond(double fps, bool stopped) const {
  const bool own_in_place = yaw_source == YawSource::kPath && in_place_turn_threshold_rad_s > 0;
  return stopped && own_in_place ? in_place_turn_threshold_rad_s : TurnThresholdRadPerSecond(fps);
}

std::vector<std::string> MotionOptions::Warnings(double fps) const {
  std::vector<std::string> out;
  const std::string p = "preset '" + name + "': ";
  const std::string unit = VUnit(forward_signal);
  if (forward_threshold >= v_clip_max)
    out.push_back(p + "forward can never fire: forward_threshold " + Num(forward_threshold) +
                  " >= v_clip_max " + Num(v_clip_max) + " (" + unit + ")");
  if (backward_threshold <= v_clip_min)
    out.push_back(p + "backward can never fire: backward_threshold " + Num(backward_threshold) +
                  " <= v_clip_min " + Num(v_clip_min) + " (" + unit + ")");
  if (forward_signal == ForwardSignal::kCosine) {  // each said once: the clip limits may be the cosine's too
    if (forward_threshold >= 1 && forward_threshold < v_clip_max)
      out.push_back(p + "forward can never fire: forward_threshold " + Num(forward_threshold) +
                    " >= 1, the largest cosine");
    if (backward_threshold <= -1 && backward_threshold > v_clip_min)
      out.push_back(p + "backward can never fire: backward_threshold " + Num(backward_threshold) +
                    " <= -1, the smallest cosine");
  } else if (fps > 0) {
    // Moving at all gives |v| = fps * cos(angle); a clip far below that leaves
    // v saturated on every moving frame.
    if (v_clip_max < 0.5 * fps)
      out.push_back(p + "forward signal unit_translation_per_second is about " + Num(fps) +
                    " per second on every moving frame at " + Num(fps) +
                    " fps (|t| = 1 per frame), so clipping to [" + Num(v_clip_min) + ", " +
                    Num(v_clip_max) + "] saturates it: v only says 'moving', not how much");
  }
  const double turn_rad_s = TurnThresholdRadPerSecond(fps);
  // With the path yaw source, frames labelled stop have a threshold of their
  // own: turns on the spot still fire when only the walking one is too high.
  const double in_place = in_place_turn_threshold_rad_s;
  const bool own_in_place = yaw_source == YawSource::kPath && in_place > 0;
  const std::string which = own_in_place ? " while walking" : "";
  const std::string on_the_spot =
      own_in_place ? " (turns on the spot use in_place_turn_threshold_rad_s " + Num(in_place) + ")" : "";
  if (turn_rad_s >= w_clip_max_rad_s)
    out.push_back(p + "left turn" + which + " can never fire: turn threshold " + Num(turn_rad_s) +
                  " rad/s >= w_clip_max_rad_s " + Num(w_clip_max_rad_s) + on_the_spot);
  if (-turn_rad_s <= w_clip_min_rad_s)
    out.push_back(p + "right turn" + which + " can never fire: turn threshold -" + Num(turn_rad_s) +
                  " rad/s <= w_clip_min_rad_s " + Num(w_clip_min_rad_s) + on_the_spot);
  if (own_in_place && in_place >= w_clip_max_rad_s)
    out.push_back(p + "left turn on the spot can never fire: in_place_turn_threshold_rad_s " + Num(in_place) +
                  " >= w_clip_max_rad_s " + Num(w_clip_max_rad_s));
  if (own_in_place && -in_place <= w_clip_min_rad_s)
    out.push_back(p + "right turn on the spot can never fire: in_place_turn_threshold_rad_s -" + Num(in_place) +
                  " <= w_clip_min_rad_s " + Num(w_clip_min_rad_s));
  if (turn_threshold_unit == TurnThresholdUnit::kRadPerFrame)
    out.push_back(p + "turn_threshold is per frame (" + Num(turn_threshold) +
                  " rad/frame) while w is per second; converted at " + Num(fps) + " fps to " +
                  Num(turn_rad_s) + " rad/s, so the threshold changes with the frame rate");
  if (!median_centered && median_window_frames > 1)
    out.push_back(p + "causal median filter delays labels by " +
                  std::to_string((median_window_frames - 1) / 2) + " frames");
  if (smoother == Smoother::kKalman)
    out.push_back(p + "causal Kalman filter lags labels by about " +
                  Num(std::round(std::sqrt(kalman_r / kalman_q))) + " frames (R/Q = " +
                  Num(kalman_r / kalman_q) + "); labels are made offline, rts has no lag");
  return out;
}

nlohmann::json ToJson(const MotionOptions& o) {
  nlohmann::json j = {{"name", o.name},
                      {"notes", o.notes},
                      {"forward_signal", ToString(o.forward_signal)},
                      {"v_unit", VUnit(o.forward_signal)},
                      {"cosine_min_horizontal_norm", o.cosine_min_horizontal_norm},
                      {"cosine_gaze_tolerance_deg", o.cosine_gaze_tolerance_deg},
                      {"speed_gate", o.speed_gate},
                      {"speed_gate_ramp_into_stops", o.speed_gate_ramp_into_stops},
                      {"speed_gate_pace_quantile", o.speed_gate_pace_quantile},
                      {"estimate_mounting", o.estimate_mounting},
                      {"mounting_pitch_down_deg", o.mounting_pitch_down_deg},
                      {"mounting_roll_deg", o.mounting_roll_deg},
                      {"yaw_source", ToString(o.yaw_source)},
                      {"path_window_s", o.path_window_s},
                      {"path_end_samples", o.path_end_samples},
                      {"path_camera_weight", o.path_camera_weight},
                      {"in_place_window_s", o.in_place_window_s},
                      {"in_place_turn_threshold_rad_s", o.in_place_turn_threshold_rad_s},
                      {"stop_turn_min_deg", o.stop_turn_min_deg},
                      {"stop_turn_max_sweep_deg", o.stop_turn_max_sweep_deg},
                      {"v_clip_min", o.v_clip_min},
                      {"v_clip_max", o.v_clip_max},
                      {"w_clip_min_rad_s", o.w_clip_min_rad_s},
                      {"w_clip_max_rad_s", o.w_clip_max_rad_s},
                      {"median_window_frames", o.median_window_frames},
                      {"median_centered", o.median_centered},
                      {"smoother", ToString(o.smoother)},
                      {"kalman_q", o.kalman_q},
                      {"kalman_r", o.kalman_r},
                      {"forward_threshold", o.forward_threshold},
                      {"backward_threshold", o.backward_threshold},
                      {"turn_threshold", o.turn_threshold},
                      {"turn_threshold_unit", ToString(o.turn_threshold_unit)},
                      {"turn_release_fraction", o.turn_release_fraction},
                      {"walking_turn_hold_s", o.walking_turn_hold_s},
                      {"min_run_frames", o.min_run_frames},
                      {"frame_counts_fps", o.frame_counts_fps},
                      {"forward_speed_m_s", o.forward_speed_m_s},
                      {"turn_rate_rad_s", o.turn_rate_rad_s}};
  return j;
}

MotionOptions MotionOptionsFromJson(const nlohmann::json& j, const std::string& where, const MotionOptions& start) {
  JsonFields f(j, kWhat, where);
  f.RejectNulls();
  MotionOptions o = start;
  f.Optional("name", o.name);
  f.Optional("notes", o.notes);
  o.forward_signal = EnumFromString(f, "forward_signal", o.forward_signal, kForwardSignals);
  if (f.Has("v_unit")) {
    std::string v_unit;
    f.Optional("v_unit", v_unit);
    if (v_unit != VUnit(o.forward_signal))
      f.Fail("v_unit", "is '" + v_unit + "' but forward_signal '" + ToString(o.forward_signal) +
                           "' gives v in '" + VUnit(o.forward_signal) + "'");
  }
  f.Optional("cosine_min_horizontal_norm", o.cosine_min_horizontal_norm);
  f.Optional("cosine_gaze_tolerance_deg", o.cosine_gaze_tolerance_deg);
  f.Optional("speed_gate", o.speed_gate);
  f.Optional("speed_gate_ramp_into_stops", o.speed_gate_ramp_into_stops);
  f.Optional("speed_gate_pace_quantile", o.speed_gate_pace_quantile);
  f.Optional("estimate_mounting", o.estimate_mounting);
  f.Optional("mounting_pitch_down_deg", o.mounting_pitch_down_deg);
  f.Optional("mounting_roll_deg", o.mounting_roll_deg);
  o.yaw_source = EnumFromString(f, "yaw_source", o.yaw_source, kYawSources);
  f.Optional("path_window_s", o.path_window_s);
  f.Optional("path_end_samples", o.path_end_samples);
  f.Optional("path_camera_weight", o.path_camera_weight);
  f.Optional("in_place_window_s", o.in_place_window_s);
  f.Optional("in_place_turn_threshold_rad_s", o.in_place_turn_threshold_rad_s);
  f.Optional("stop_turn_min_deg", o.stop_turn_min_deg);
  f.Optional("stop_turn_max_sweep_deg", o.stop_turn_max_sweep_deg);
  f.Optional("v_clip_min", o.v_clip_min);
  f.Optional("v_clip_max", o.v_clip_max);
  f.Optional("w_clip_min_rad_s", o.w_clip_min_rad_s);
  f.Optional("w_clip_max_rad_s", o.w_clip_max_rad_s);
  f.Optional("median_window_frames", o.median_window_frames);
  f.Optional("median_centered", o.median_centered);
  o.smoother = EnumFromString(f, "smoother", o.smoother, kSmoothers);
  f.Optional("kalman_q", o.kalman_q);
  f.Optional("kalman_r", o.kalman_r);
  f.Optional("forward_threshold", o.forward_threshold);
  f.Optional("backward_threshold", o.backward_threshold);
  f.Optional("turn_threshold", o.turn_threshold);
  o.turn_threshold_unit = EnumFromString(f, "turn_threshold_unit", o.turn_threshold_unit, kTurnUnits);
  f.Optional("turn_release_fraction", o.turn_release_fraction);
  f.Optional("walking_turn_hold_s", o.walking_turn_hold_s);
  f.Optional("min_run_frames", o.min_run_frames);
  f.Optional("frame_counts_fps", o.frame_counts_fps);
  f.Optional("forward_speed_m_s", o.forward_speed_m_s);
  f.Optional("turn_rate_rad_s", o.turn_rate_rad_s);
  f.RejectUnknown();
  try {
    o.Check();
  } catch (const Error& e) {
    throw Error(kWhat, where, e.problem());  // Check() knows the field, not the file
  }
  return o;
}

void RequireEveryPresetField(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) return;  // MotionOptionsFromJson says what it is
  const nlohmann::json fields = ToJson(MotionOptions{});
  std::string missing;
  int count = 0;
  for (const auto& [key, value] : fields.items()) {
    if (key == "name" || key == "notes" || key == "v_unit" || j.contains(key)) continue;
    if (count++ < 5) missing += (count > 1 ? ", " : "") + key;
  }
  if (count > 5) missing += " and " + std::to_string(count - 5) + " more";
  if (count > 0)
    throw Error("motion preset", where,
                "lacks " + std::to_string(count) + (count > 1 ? " fields (" : " field (") + missing +
                    "); name every field, or take the rest from a preset with \"base\": \"default\"");
}

MotionOptions LoadMotionPreset(const std::string& path) {
  const nlohmann::json j = ReadJsonFile(path, "motion preset");
  RequireEveryPresetField(j, path);
  return MotionOptionsFromJson(j, path);
}

}  // namespace egonav::motion
