// The motion stage of SPEC §3-4 as pure functions, and the pipeline chaining
// them. Every intermediate is kept per frame so tools can plot and audit it.
//
//   auto mount = EstimateMounting(motions);                 // or from options
//   MotionResult r = RunMotionPipeline(motions, options, fps);
//   r.frames[k].action   // discrete label of frame k
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/geometry/relative_motion.h"
#include "core/motion/action.h"
#include "core/motion/motion_options.h"

namespace egonav::motion {

struct FrameSignals {
  double v_raw = 0, w_raw = 0;            // after projection (w in rad/s)
  double v_clipped = 0, w_clipped = 0;    // after step 1
  double v_median = 0, w_median = 0;      // after step 2
  double v_filtered = 0, w_filtered = 0;  // after step 3
  bool valid = false;                     // v/w measured (false: held from neighbours)
  Action discrete;                        // after thresholds, before the mode filter
  Action action;                          // final automatic label
};

struct Mounting {
  double pitch_down_rad = 0;
  double roll_rad = 0;
  bool estimated = false;
};

struct MotionResult {
  Mounting mounting;
  std::vector<FrameSignals> frames;
  std::vector<std::string> warnings;
};

// Camera mounting pitch/roll from the trajectory: the up direction is the one
// orthogonal to the translation directions (people walk on a floor), refined by
// the dominant rotation axis (turns are about the vertical).
Mounting EstimateMounting(const std::vector<geometry::RelativeMotion>& motions);

// Projection: v_k (unit per ForwardSignal) and w_k (rad/s) for each step in
// the robot frame given by `robot_from_cam`. Invalid steps get valid=false.
void Project(const std::vector<geometry::RelativeMotion>& motions, const Eigen::Matrix3d& robot_from_cam,
             ForwardSignal forward_signal, std::vector<double>& v, std::vector<double>& w,
             std::vector<bool>& valid);

std::vector<double> Clip(const std::vector<double>& x, double lo, double hi);
std::vector<double> MedianFilter(const std::vector<double>& x, int window, bool centered);
// Random-walk Kalman filter (x_k = x_{k-1} + q, z_k = x_k + r), causal.
std::vector<double> KalmanFilter(const std::vector<double>& z, double q, double r);
// Same model, forward filter then Rauch-Tung-Striebel backward pass: zero lag.
std::vector<double> RtsSmoother(const std::vector<double>& z, double q, double r);
Action Discretize(double v, double w_rad_s, const MotionOptions& options, double fps);
// Runs shorter than min_run take the action of the preceding run (the first run
// the following one).
std::vector<Action> ModeFilter(const std::vector<Action>& actions, int min_run);

MotionResult RunMotionPipeline(const std::vector<geometry::RelativeMotion>& motions,
                               const MotionOptions& options, double fps);

}  // namespace egonav::motion
