// The motion stage of SPEC §3-4 as pure functions, and the pipeline chaining
// them. Every intermediate is kept per frame so tools can plot and audit it.
//
//   MotionOptions options = LoadMotionPreset("assets/presets/default.json");
//   MotionResult r = RunMotionPipeline(motions, options, fps);  // motions from VO or poses
//   r.frames[k].action   // discrete label of frame k (the step from frame k-1 to k)
//   r.warnings           // options.Warnings(fps) plus notes about the mounting
//
// With options.yaw_source == kPath, w_k is replaced before clipping by the
// yaw rate of core/motion/yaw_source.h (travel heading while the smoothed v
// says forward/backward, the camera's net rotation otherwise), frames
// labelled stop use in_place_turn_threshold_rad_s when it is set, and a stop
// between two stretches of travel across which the body did not turn
// (stop_turn_min_deg, StopTurns) has no turn on the spot.
// Frames: motions are camera-optical (x right, y down, z forward); the signals
// are in the robot frame (x forward, y left, z up) given by
// robot_from_cam = geometry::RobotFromCamera(pitch, roll). Per step k:
//   R_robot = robot_from_cam * prev_R_curr * robot_from_cam^T,
//   w_k     = YawOf(R_robot) / dt_k                     [rad/s, + = left]
//   t_robot = robot_from_cam * direction_in_prev        [unit]
//   v_k     = per ForwardSignal (motion_options.h)
// Stationary steps give v = 0. Steps whose rotation (translation) was not
// measured keep rotation_valid (translation_valid) = false: their w (v) is
// flagged invalid and holds the last valid value (the first valid value before
// any), so filters see a continuous signal but the flag is never lost.
// The first step (dt = 0) has neither.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/relative_motion.h"
#include "core/motion/action.h"
#include "core/motion/motion_options.h"

namespace egonav::motion {

struct FrameSignals {
  // After projection and hold (v per ForwardSignal, w in rad/s). With
  // YawSource::kPath, w_raw is the composed yaw rate (path or in place).
  double v_raw = 0, w_raw = 0;
  double w_camera = 0;                    // the camera's per-step yaw rate (held), rad/s
  bool translating = false;               // kPath: w_raw came from the travel heading
  double v_clipped = 0, w_clipped = 0;    // after step 1
  double v_median = 0, w_median = 0;      // after step 2
  double v_filtered = 0, w_filtered = 0;  // after step 3
  bool valid = false;                     // v and w both measured (false: held from neighbours)
  bool v_valid = false;                   // v measured on this step
  bool w_valid = false;                   // w measured on this step
  Action discrete;                        // after thresholds, before the mode filter
  Action action;                          // final automatic label
};

struct Mounting {
  double pitch_down_rad = 0;  // as taken by geometry::RobotFromCamera
  double roll_rad = 0;
  bool estimated = false;     // false: level assumed / taken from options
};

struct MotionResult {
  Mounting mounting;
  std::vector<FrameSignals> frames;  // one per motion
  // How far the camera looked off its direction of travel while walking, the
  // median in degrees (MedianGazeOffPathDeg in yaw_source.h): a few degrees
  // for a phone held ahead of the body, ~25 for a head-worn camera. NaN when
  // the video walks too little to tell.
  double gaze_off_path_median_deg = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> warnings;
};

// Camera mounting pitch/roll from the trajectory: the camera's mean
// orientation to gravity over the video. The up direction is the normal of
// the plane spanned by the directions of travel (people walk on a floor).
// Directions are summed over windows of `window_s` seconds, which cancels most
// of the head bob (two cycles at 2 Hz); windows that are incoherent or only
// partly moving are skipped and windows > ~6 deg off the fitted plane dropped
// before one refit. Every window is taken into the first camera of its
// segment (segments end at a VO failure and after 60 s, before chained
// rotations drift far), all segments make one fit, and the up found is
// averaged over every frame's camera; in each window's own first camera, the
// gait's nod and sway sampled at its rhythm had tilted the estimate. The
// dominant rotation axis (turns are about the vertical) refines the plane's
// normal where the two agree within 10 deg, and replaces it where the plane
// rests on little (under 6 windows, or directions that fan out little, as
// after each of frequent VO failures).
// Hand-held synthetic walks, ORB VO (`egonav eval labels` against their
// poses): 1.0 deg off on average, at most 2.3 (3.7 and 8.8 before).
// When the directions do not span a plane (a straight
// walk with a steady gaze), the dominant rotation axis made orthogonal to the
// travel direction is used instead; with no translation at all, the dominant
// rotation axis alone, where it could be the vertical (within 60 deg of the
// camera's -y; a nod's axis is not). The sign is chosen
// near -y of the optical frame (camera y points down). estimated = false (level)
// when neither gives a direction.
Mounting EstimateMounting(const std::vector<geometry::RelativeMotion>& motions, double window_s = 1.0);
// Pitch/roll such that RobotFromCamera(pitch, roll) maps `up_in_cam` to robot +z.
Mounting MountingFromUp(const Eigen::Vector3d& up_in_cam);
// What EstimateMounting estimates, from exact poses in a z-up world (a sim
// walk's ground truth): the camera's mean orientation to gravity over the
// poses given. estimated = false when there are none.
Mounting MeanMountingOfPoses(const std::vector<geometry::TimedPose>& world_from_cam);
// Angle between the up directions of two mountings, radians.
double MountingErrorRad(const Mounting& a, const Mounting& b);

struct ProjectedSignals {
  std::vector<double> v, w;  // raw values; invalid entries are 0 (see HoldInvalid)
  std::vector<bool> v_valid, w_valid;
};
ProjectedSignals Project(const std::vector<geometry::RelativeMotion>& motions,
                         const Eigen::Matrix3d& robot_from_cam, ForwardSignal forward_signal,
                         double cosine_min_horizontal_norm = 0.5, double cosine_gaze_tolerance_deg = 0);
// The forward cosine of a step whose horizontal direction is `angle_rad` off
// robot forward, when the body's forward may be up to `gaze_tolerance_rad`
// off the camera's (MotionOptions::cosine_gaze_tolerance_deg): 1 within the
// tolerance, then cos of the angle beyond it stretched onto [0, pi], so that
// straight back stays -1. cos(angle_rad) for a tolerance of 0.
double GazeTolerantCosine(double angle_rad, double gaze_tolerance_rad);

// The walking pace of a session, in image-motion rate (px/s): the
// `quantile` of the translating steps' rates (0.5 = the median); when the
// rates fall into two clearly separate groups (standing with a swaying hand
// or turning on the spot vs walking: a two-class split of log rates whose
// group medians differ by at least `min_separation` times), the median of
// the faster group, so that a video that is half stops still compares with
// walking. 0 without rates.
double WalkingPaceRate(const std::vector<geometry::RelativeMotion>& motions, double quantile = 0.5,
                       double min_separation = 5.0);

// The speed gate of MotionOptions::speed_gate: v_k *= min(1, rate_k /
// WalkingPaceRate(motions, pace_quantile)). Steps without a measured rate
// keep v; a session with no rates at all is returned unchanged. The default
// quantile is the median; the motion pipeline passes
// MotionOptions::speed_gate_pace_quantile (0.65 by default).
std::vector<double> ApplySpeedGate(const std::vector<double>& v,
                                   const std::vector<geometry::RelativeMotion>& motions, bool ramp_into_stops = false,
                                   double pace_quantile = 0.5);
// Each step's speed proxy (RelativeMotion::parallax_rate_px_s, one mean per
// keyframe interval). With ramp_into_stops, an interval that the camera ends
// standing still (the next step is stationary) is a deceleration: its rate
// falls linearly from twice its mean at the interval's start to 0 at its end,
// which keeps the mean.
std::vector<double> SpeedProxyRates(const std::vector<geometry::RelativeMotion>& motions, bool ramp_into_stops);

// Invalid entries take the last valid value before them, leading ones the
// first valid value; all invalid -> zeros.
std::vector<double> HoldInvalid(const std::vector<double>& x, const std::vector<bool>& valid);
std::vector<double> Clip(const std::vector<double>& x, double lo, double hi);
// Median over `window` samples (odd): centered = [k-h, k+h] (zero delay),
// causal = [k-window+1, k] (delay (window-1)/2); truncated at the ends.
std::vector<double> MedianFilter(const std::vector<double>& x, int window, bool centered);
// Random-walk Kalman filter (x_k = x_{k-1} + noise(q), z_k = x_k + noise(r)),
// causal; starts at x_0 = z_0 with variance r. Steady-state gain ~ sqrt(q/r).
// Samples `measured` marks false (VO failed there; empty: all measured) are
// predicted, not updated: a value held through a gap is not taken for data.
std::vector<double> KalmanFilter(const std::vector<double>& z, double q, double r,
                                 const std::vector<bool>& measured = {});
// Same model, forward filter then Rauch-Tung-Striebel backward pass: zero lag
// (across a gap it passes from the value before to the value after).
std::vector<double> RtsSmoother(const std::vector<double>& z, double q, double r,
                                const std::vector<bool>& measured = {});
// Thresholds per options (v in the forward-signal unit, w in rad/s; a turn
// threshold in rad/frame is converted with fps).
Action Discretize(double v, double w_rad_s, const MotionOptions& options, double fps);
// Angular part alone: left if w > threshold, right if w < -threshold (rad/s).
Angular DiscretizeTurn(double w_rad_s, double threshold_rad_s);
// Turns with hysteresis over a sequence: frame k starts a turn when
// |w_k| > start_threshold_rad_s[k]; a turn continues while |w| stays above
// release_fraction times the threshold that started it and w keeps its sign
// (release_fraction 1 = DiscretizeTurn per frame).
std::vector<Angular> DiscretizeTurns(const std::vector<double>& w_rad_s,
                                     const std::vector<double>& start_threshold_rad_s, double release_fraction);
// MotionOptions::walking_turn_hold_s in frames: each run of turns whose last
// frame walks (linear forward or backward) goes on for up to `hold_frames`
// more frames, over frames that walk straight (never into a stop or another
// turn).
std::vector<Angular> HoldWalkingTurns(const std::vector<Angular>& turns, const std::vector<Linear>& linear,
                                      int hold_frames);
// Runs shorter than min_run take the action of the preceding run; leading
// short runs take the action of the first run that is at least min_run long
// (if none is, the longest run's).
std::vector<Action> ModeFilter(const std::vector<Action>& actions, int min_run);
// Frames `measured` marks false (VO failed) keep the action of the last
// measured frame before them, leading ones the first after: nothing is
// labelled from frames nothing was measured on. All unmeasured: unchanged.
std::vector<Action> HoldOverUnmeasured(std::vector<Action> actions, const std::vector<bool>& measured);

// Checks options and fps (> 0); throws Error for bad ones.
MotionResult RunMotionPipeline(const std::vector<geometry::RelativeMotion>& motions,
                               const MotionOptions& options, double fps);

}  // namespace egonav::motion
