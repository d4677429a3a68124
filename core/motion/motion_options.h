// Every parameter of the kinematic projection, smoothing and discretization
// (SPEC §3-4), with its unit. Presets in assets/presets/*.json are this struct
// in JSON (field names = member names); `Check()` rejects nonsense and
// `Warnings()` names settings that cannot fire an action.
//
// Units: w (yaw rate) is always rad/s. v (the forward signal) has the unit set
// by `forward_signal`; every member whose name starts with `v_` and the
// forward/backward thresholds are in that unit. ToJson also writes the derived
// field "v_unit" ("cosine" | "unit_translations_per_s"); a preset that carries
// it must agree with its forward_signal, so a threshold copied between presets
// of different units is caught on load.
//
//   MotionOptions o = LoadMotionPreset("assets/presets/default.json");  // Error names file + field
//   for (const std::string& w : o.Warnings(60.0)) std::cerr << w << "\n";
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace egonav::motion {

// How the forward signal v is formed from the unit translation direction t_k
// (expressed in the robot frame of the previous step).
enum class ForwardSignal {
  // v = cosine between the motion direction and robot forward, taken in the
  // horizontal plane: v = t_x / max(|(t_x, t_y)|, cosine_min_horizontal_norm).
  // Dimensionless in [-1, 1]; 0 when the camera stands still. The horizontal
  // projection drops the vertical head bob (which otherwise tilts t by up to
  // ~40 deg at 0.65 m/s with 3 cm bob); the floor on the norm keeps a step
  // that is mostly vertical from counting as a full forward step.
  kCosine,
  // v = n_fwd . t_k / dt with |t_k| = 1 per frame: the literal published
  // formula, in "unit translations per second" (60 at 60 fps going straight,
  // whatever the walking speed).
  kUnitTranslationPerSecond,
};

// Units the turn threshold may be given in.
enum class TurnThresholdUnit { kRadPerSecond, kRadPerFrame };

// Where the yaw rate w comes from (core/motion/yaw_source.h).
enum class YawSource {
  // w = the camera's yaw rate (published, SPEC §3): a wandering gaze is a turn.
  kCamera,
  // While the camera translates (the smoothed forward signal says forward or
  // backward): the rate of change of the heading of the travel direction on
  // the floor (a differential-drive robot's heading is its direction of
  // travel), over a centred window of path_window_s. Otherwise (stopped,
  // turning on the spot): the camera's net rotation over in_place_window_s.
  kPath,
};

enum class Smoother {
  kKalman,  // causal random-walk Kalman filter (published; lags ~sqrt(R/Q) frames)
  kRts,     // Rauch-Tung-Striebel smoother: same model, forward-backward, zero lag
  kNone,
};

const char* ToString(ForwardSignal s);      // "cosine" | "unit_translation_per_second"
const char* ToString(TurnThresholdUnit u);  // "rad_per_s" | "rad_per_frame"
const char* ToString(Smoother s);           // "kalman" | "rts" | "none"
const char* ToString(YawSource s);          // "camera" | "path"
// Unit of v for a forward signal: "cosine" | "unit_translations_per_s".
const char* VUnit(ForwardSignal s);

struct MotionOptions {
  std::string name = "default";  // preset name, recorded in outputs
  std::string notes;             // free text: interpretation, provenance of the numbers

  // Projection into the robot frame.
  ForwardSignal forward_signal = ForwardSignal::kCosine;
  // kCosine only: floor on the horizontal norm of the unit direction (0, 1].
  double cosine_min_horizontal_norm = 0.5;
  // kCosine only: how far the body's forward may be from the camera's, in
  // degrees, [0, 85]. A head-worn camera (glasses) looks up to ~70 deg off the
  // path while its wearer walks straight on (SPEC §7), so the cosine of the
  // motion against the camera's forward calls such a walk a stop. Within the
  // tolerance a step counts as straight ahead (v = 1); beyond it the angle is
  // stretched onto [0, 180] deg (straight back is still -1). 0 = the plain
  // cosine, right for a phone held ahead of the body or a chest mount.
  double cosine_gaze_tolerance_deg = 0;
  // kCosine only: scale v by the step's image-motion rate relative to the
  // session's walking pace (RelativeMotion::parallax_rate_px_s over
  // WalkingPaceRate in motion_pipeline.h, capped at 1). The cosine alone has no speed, so the slow start and end of
  // a walk, and a phone swinging round a person turning on the spot, would
  // count as walking; with the gate, v > 0.5 means "moving at more than half
  // the usual walking pace, roughly along the camera's forward axis".
  bool speed_gate = true;
  // Speed gate: a keyframe interval that ends with the camera standing still
  // carries its mean image-motion rate to its end, though the walker slows
  // down through it; ramp it from twice the mean to 0 instead
  // (SpeedProxyRates in motion_pipeline.h), so that stops are not late.
  bool speed_gate_ramp_into_stops = false;
  // Speed gate: the walking pace is this quantile of the translating steps'
  // rates (WalkingPaceRate). Above the median, so that a video with long
  // stops and turns on the spot (a phone swinging round the turning person
  // translates too) still compares with its walking: with the median, the
  // pipeline test's 6 s walk (2 s walking, 1 s stop, 1.5 s turn) took the
  // turn's rate as the pace. Measured with VO's scale chain (bench/tune_preset,
  // 2026-12-18): 0.5 / 0.6 / 0.65 / 0.7 give 89.9 / 90.2 / 90.3 / 90.3 % over
  // 14 hand-held walks, 63 / 82 / 86 / 86 % on that test walk, 71.2 / 70.3 /
  // 69.7 / 69.2 % head-worn.
  double speed_gate_pace_quantile = 0.65;
  bool estimate_mounting = true;       // estimate camera pitch/roll from the trajectory
  // Used when estimate_mounting is false, passed to geometry::RobotFromCamera as is
  // (its doc: + = looking down; note the implementation currently tilts the
  // optical axis up for + -- reported to the geometry owner).
  double mounting_pitch_down_deg = 0;
  double mounting_roll_deg = 0;        // used when estimate_mounting is false; + = right side down

  // Yaw rate source (see YawSource and core/motion/yaw_source.h).
  YawSource yaw_source = YawSource::kPath;
  // kPath: centred window of the travel-heading rate, seconds; about one
  // stride (two steps, ~1.05 s at 1.9 steps/s) cancels the sway of the walk.
  double path_window_s = 1.0;
  // kPath: valid samples averaged at each end of the window (VO noise), >= 1.
  int path_end_samples = 3;
  // kPath, while translating: weight in [0, 1] of the camera's net rotation
  // rate (over in_place_window_s) mixed into the travel-heading rate.
  double path_camera_weight = 0;
  // kPath, while not translating: centred window of the camera's net
  // rotation, seconds (0 = the per-step camera yaw rate). A glance that
  // returns nets little rotation; a turn on the spot accumulates it.
  double in_place_window_s = 1.0;
  // kPath: turn threshold for frames labelled stop (turning on the spot),
  // rad/s, applied to the windowed net rotation; 0 = use turn_threshold.
  // Gaze re-aiming while standing nets up to ~0.35 rad (hand-held) over the
  // window, a turn on the spot turns at ~0.8 rad/s; half of that on a centred
  // window places the onset where the turn starts.
  double in_place_turn_threshold_rad_s = 0.4;
  // kPath: a stop between two stretches of travel across which the body
  // turned less than this, degrees (StopTurns in yaw_source.h: the camera's
  // turn across it less the change of where it looked relative to the
  // travel), had no turn on the spot: its in-place rate is 0, so glances
  // while standing are not turns. The zeros also reach the walking frames
  // next to the stop through the smoother. 0 = off. Offline only: it needs
  // the travel after the stop.
  double stop_turn_min_deg = 0;
  // kPath, with stop_turn_min_deg: unless the camera's heading swept more than
  // this over the stop, degrees: turns on the spot that cancel out (left,
  // then back) sweep far; glances while standing swept at most 17 deg
  // hand-held, 50 head-worn, real turns at least 63 (24 simulated walks).
  double stop_turn_max_sweep_deg = 60;

  // 1. Clipping; v in the forward-signal unit, w in rad/s.
  double v_clip_min = -1.0;
  double v_clip_max = 1.0;
  double w_clip_min_rad_s = -1.5;
  double w_clip_max_rad_s = 1.5;

  // 2. Median filter.
  int median_window_frames = 5;  // odd, >= 1 (1 = off)
  bool median_centered = true;   // true: zero delay; false: causal (delay (N-1)/2 frames)

  // 3. Random-walk Kalman model on v and w separately. Only the ratio R/Q
  // changes the estimate (the variances are per frame, in signal units^2).
  Smoother smoother = Smoother::kRts;
  double kalman_q = 0.005;  // process noise variance per frame
  double kalman_r = 0.5;    // measurement noise variance

  // 4. Discretization; v thresholds in the forward-signal unit.
  // Gaze off the path: with kCosine, v = cos(gaze offset) while walking, so
  // forward_threshold 0.5 still calls a walk with the gaze up to 60 deg off the
  // path "forward". w is the camera's yaw rate, so a wandering gaze shows up in
  // w; turn_threshold must sit above its rate (~0.2-0.35 rad/s for +-25 deg over
  // 6-9 s) and below deliberate turns (0.8 rad/s in place).
  double forward_threshold = 0.5;    // v > this -> forward
  double backward_threshold = -0.5;  // v < this -> backward
  double turn_threshold = 0.3;       // |w| > this -> turn, in turn_threshold_unit
  TurnThresholdUnit turn_threshold_unit = TurnThresholdUnit::kRadPerSecond;
  // Hysteresis, in (0, 1]: a turn that has started lasts until |w| falls
  // below this fraction of the threshold that started it (turn_threshold or
  // in_place_turn_threshold_rad_s); 1 = none. The start threshold must clear
  // gaze wander, but a turn ends where the body's rate has fallen to half of
  // its turning rate, which is below that threshold for veers.
  double turn_release_fraction = 1.0;
  // A turn made while walking is held this long past where the signal ends
  // it, seconds (0 = off), over frames that walk straight. The body is the
  // last out of a turn: the gaze leads it (people look where they are going)
  // and a phone held ahead of the body's turning axis moves sideways while
  // turning, so its travel heading leads the body's by atan(w * d / v); both
  // yaw cues end a veer early (19 veers of 10 simulated hand-held walks:
  // 12.4 frames early on average; 5.3 with the default preset's 0.15 s).
  double walking_turn_hold_s = 0;

  // Mode filter.
  int min_run_frames = 12;  // action runs shorter than this take the preceding action

  // The frame rate the frame-count fields above are given for, frames per
  // second; 0 = use them as given at every rate. At another rate they are
  // rescaled to last as long in seconds (ScaledToFrameRate): the median's
  // half-width and min_run_frames by fps / this, rounded, and kalman_q by
  // (this / fps)^2, so that the smoother's time constant (about sqrt(R/Q)
  // frames) stays the same in seconds. SPEC's numbers are per frame of 60 fps
  // phone video. Measured on 6 simulated hand-held walks filmed at 30 fps:
  // 88.1 % as given, 91.3 % rescaled from 60 fps (q x 4; x 8 gave 91.6).
  double frame_counts_fps = 0;

  // Robot commands written to exported episodes.
  double forward_speed_m_s = 0.2;  // v_nom
  double turn_rate_rad_s = 0.4;    // w_turn (AgileX CobotMagic)

  void Check() const;  // throws Error naming the field
  // Human-readable warnings for settings that can never produce an action
  // (e.g. forward threshold at or above the clip maximum), for thresholds in a
  // unit that differs from the signal's, and for causal filters that delay the
  // labels, at the given frame rate (frames per second, > 0).
  std::vector<std::string> Warnings(double fps) const;
  // Turn threshold converted to rad/s at the given frame rate.
  double TurnThresholdRadPerSecond(double fps) const;
  // The threshold (rad/s) that starts a turn on a frame labelled `stopped`
  // or not: with the path yaw source, turns on the spot have their own
  // (in_place_turn_threshold_rad_s, when set).
  double TurnThresholdRadPerSecond(double fps, bool stopped) const;
};

// `options` with the frame-count fields rescaled from frame_counts_fps to
// `fps` (> 0): median_window_frames 5 at 60 fps is 3 at 30 and 9 at 120,
// min_run_frames 12 is 6 and 24, kalman_q is x4 and /4; the result's
// frame_counts_fps is `fps`, so rescaling it again changes nothing. Unchanged
// when frame_counts_fps is 0 or equals fps. RunMotionPipeline applies it.
MotionOptions ScaledToFrameRate(MotionOptions options, double fps);
// Whether two frame rates are one (within 1 ppm: a container's 60 fps comes
// out as 60.00000000000021 from its time base).
bool SameFrameRate(double a_fps, double b_fps);

nlohmann::json ToJson(const MotionOptions& options);
// `where` (a file path or "") prefixes errors; unknown fields are errors.
// Fields `j` lacks keep their values in `start` (MotionOptions' own defaults
// are the behaviour before each field existed, which older sessions need).
MotionOptions MotionOptionsFromJson(const nlohmann::json& j, const std::string& where,
                                    const MotionOptions& start = {});
// Throws Error naming `where` when `j` lacks fields a complete preset names
// (all of ToJson's but name, notes and v_unit), listing the first five.
void RequireEveryPresetField(const nlohmann::json& j, const std::string& where);
// A complete preset file (RequireEveryPresetField). Files that name a "base"
// preset are read by pipeline::LoadPreset, which knows the bundled ones.
MotionOptions LoadMotionPreset(const std::string& path);

}  // namespace egonav::motion
