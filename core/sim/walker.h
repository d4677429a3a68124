// The synthetic walker: a body driven by scripted intents with smooth,
// acceleration- and jerk-limited velocity changes, and a camera (head-worn or
// hand-held) moving on top of it with the head bob, sway, pitch/roll
// oscillation and wandering gaze of real walking (SPEC §7), or chest-mounted,
// riding the torso without any gaze.
//
// World frame: z up, floor at z = 0; the body starts at the origin facing +x.
// Body frame: x forward, y left, z up. The camera pose is world_from_cam in the
// optical frame (x right, y down, z forward).
//
// Ground-truth labels (per frame, from the BODY velocity, never the gaze):
//   linear  = forward  if v_m_s >  0.5 * walk_speed_m_s,
//             backward if v_m_s < -0.5 * step_back_speed_m_s, else stop;
//   angular = left     if w_rad_s >  0.5 * veer_rate_rad_s,
//             right    if w_rad_s < -0.5 * veer_rate_rad_s, else straight;
// where v_m_s / w_rad_s are the body's commanded velocities after the
// acceleration limits. A transition is thus labelled at the frame where the
// smoothed command crosses half its nominal value: a stop segment after a walk
// becomes "stop" about 0.4 s into the deceleration; turning in place gives
// stop_left / stop_right; veering gives forward_left / forward_right.
//
//   WalkerOptions options;                       // style head, 0.65 m/s
//   IntentScript script = RandomIntentScript(20.0, seed, options);
//   std::vector<WalkFrame> frames = SimulateWalker(script, options, 60.0, 20.0, seed);
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/motion/action.h"
#include "core/sim/intent.h"

namespace egonav::sim {

enum class CameraStyle {
  kHead,      // head-worn camera (glasses): eye height, large gaze wander
  kHandheld,  // phone held in front of the chest (0.3 m below the eyes), pitched down, steadier
  kChest,     // phone or action camera strapped to the chest: no gaze, turns with the torso's
              // counter-rotation against the pelvis at the stride frequency
};
std::string ToString(CameraStyle style);  // "head", "handheld", "chest"
CameraStyle CameraStyleFromString(const std::string& name, const std::string& where);

struct WalkerOptions {
  CameraStyle style = CameraStyle::kHead;
  // Eye height above the floor, metres: the head camera's height; a phone is
  // held handheld_below_eyes_m lower (1.3 m by default), a chest mount
  // chest_below_eyes_m lower (1.27 m). Trajectory mode puts the floor this far
  // below the first pose.
  double camera_height_m = 1.6;
  double handheld_below_eyes_m = 0.3;  // handheld style: phone this far below the eyes, metres
  double handheld_pitch_down_deg = 12.0;  // handheld style: mean downward pitch of the phone
  double chest_below_eyes_m = 0.33;       // chest style: the mount this far below the eyes (sternum), metres
  double chest_pitch_down_deg = 10.0;     // chest style: downward pitch of the mount

  double walk_speed_m_s = 0.65;       // nominal walking speed
  double step_back_speed_m_s = 0.3;   // nominal backward speed (positive number)
  double turn_rate_rad_s = 0.8;       // turning in place
  double veer_rate_rad_s = 0.4;       // yaw rate while veering
  double max_linear_accel_m_s2 = 0.8;      // body acceleration limit
  double max_linear_jerk_m_s3 = 4.0;       // body jerk limit (smooth transitions)
  double max_angular_accel_rad_s2 = 2.0;   // body angular acceleration limit
  double max_angular_jerk_rad_s3 = 12.0;   // body angular jerk limit

  double step_frequency_hz = 1.9;  // steps per second (vertical bob; sway at half this)
  // Scales every oscillation and the gaze wander (bob, sway, pitch/roll, gaze);
  // 0 = the camera rides rigidly on the body, 1 = realistic.
  double camera_motion_scale = 1.0;

  void Check() const;  // throws Error naming the field
};

nlohmann::json ToJson(const WalkerOptions& options);
// Fields absent from `j` keep their defaults; unknown fields are errors.
WalkerOptions WalkerOptionsFromJson(const nlohmann::json& j, const std::string& where);

struct WalkFrame {
  double t_s = 0;
  // Body state: position on the floor (m), heading (rad, 0 = +x, left positive).
  double body_x_m = 0, body_y_m = 0, body_yaw_rad = 0;
  double v_m_s = 0;    // body forward velocity (commanded, acceleration-limited)
  double w_rad_s = 0;  // body yaw rate (commanded, acceleration-limited)
  Intent intent = Intent::kStop;  // intent commanded at this frame
  motion::Action action;          // ground-truth label (see the header comment)
  double gaze_yaw_offset_rad = 0;  // camera yaw minus body yaw (wrapped), for statistics
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();  // optical frame
};

// Ground-truth label from the body velocity (rule in the header comment).
motion::Action LabelFromBodyVelocity(double v_m_s, double w_rad_s, const WalkerOptions& options);

// Commanded body velocity of an intent at its nominal speeds.
void NominalVelocity(Intent intent, const WalkerOptions& options, double& v_m_s, double& w_rad_s);

// round(duration_s * fps) frames at t = k / fps. The script is padded with
// "stop" when shorter than duration_s and cut when longer. `seed` drives the
// gaze and the small random parts of the camera motion.
std::vector<WalkFrame> SimulateWalker(const IntentScript& script, const WalkerOptions& options,
                                      double fps, double duration_s, uint64_t seed);

// A random but plausible script covering duration_s: starts standing, walks,
// veers, stops, turns in place and steps back (every one of these appears when
// duration_s >= 6). Turns steer back towards the start so the path stays
// compact (within about 4 m of the start).
IntentScript RandomIntentScript(double duration_s, uint64_t seed, const WalkerOptions& options);

}  // namespace egonav::sim
