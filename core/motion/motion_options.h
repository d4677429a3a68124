// Every parameter of the kinematic projection, smoothing and discretization
// (SPEC §3-4), with its unit. Presets in assets/presets/*.json are this struct
// in JSON; `Check()` rejects nonsense and `Warnings()` names settings that
// cannot fire an action.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace egonav::motion {

// How the forward signal v is formed from the unit translation direction t_k.
enum class ForwardSignal {
  // v = n_fwd . t_k: cosine between motion direction and robot forward,
  // dimensionless in [-1, 1]; 0 when the camera stands still.
  kCosine,
  // v = n_fwd . t_k / dt with |t_k| = 1 per frame: the literal published
  // formula, in "unit translations per second" (60 at 60 fps going straight).
  kUnitTranslationPerSecond,
};

// Units the turn threshold may be given in.
enum class TurnThresholdUnit { kRadPerSecond, kRadPerFrame };

enum class Smoother {
  kKalman,  // causal constant-velocity Kalman filter (published; lags ~R/Q^0.5 frames)
  kRts,     // Rauch-Tung-Striebel smoother: same model, forward-backward, zero lag
  kNone,
};

struct MotionOptions {
  std::string name = "default";  // preset name, recorded in outputs

  // Projection into the robot frame.
  ForwardSignal forward_signal = ForwardSignal::kCosine;
  bool estimate_mounting = true;   // estimate camera pitch/roll from the trajectory
  double mounting_pitch_down_deg = 0;  // used when estimate_mounting is false; + = looking down
  double mounting_roll_deg = 0;        // used when estimate_mounting is false; + = right side down

  // 1. Clipping, in the unit of the forward signal / rad/s.
  double v_clip_min = -1.0;
  double v_clip_max = 1.0;
  double w_clip_min_rad_s = -1.5;
  double w_clip_max_rad_s = 1.5;

  // 2. Median filter.
  int median_window_frames = 5;  // odd, >= 1 (1 = off)
  bool median_centered = true;   // true: zero delay; false: causal (delay (N-1)/2 frames)

  // 3. Kalman filter on x = [v, w], random-walk model.
  Smoother smoother = Smoother::kRts;
  double kalman_q = 0.005;  // process noise variance per frame, in signal units^2
  double kalman_r = 0.5;    // measurement noise variance, in signal units^2

  // 4. Discretization thresholds (in the unit of the forward signal).
  double forward_threshold = 0.3;    // v > this -> forward
  double backward_threshold = -0.3;  // v < this -> backward
  double turn_threshold = 0.25;      // |w| > this -> turn, unit below
  TurnThresholdUnit turn_threshold_unit = TurnThresholdUnit::kRadPerSecond;

  // Mode filter.
  int min_run_frames = 12;  // action runs shorter than this take the preceding action

  // Robot commands written to exported episodes.
  double forward_speed_m_s = 0.2;  // v_nom
  double turn_rate_rad_s = 0.4;    // w_turn (AgileX CobotMagic)

  void Check() const;  // throws Error naming the field
  // Human-readable warnings for settings that can never produce an action
  // (e.g. forward threshold at or above the clip maximum), at the given frame rate.
  std::vector<std::string> Warnings(double fps) const;
  // Turn threshold converted to rad/s at the given frame rate.
  double TurnThresholdRadPerSecond(double fps) const;
};

nlohmann::json ToJson(const MotionOptions& options);
MotionOptions MotionOptionsFromJson(const nlohmann::json& j, const std::string& where);
MotionOptions LoadMotionPreset(const std::string& path);

}  // namespace egonav::motion
