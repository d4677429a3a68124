// Where the robot's yaw rate comes from when the camera's gaze is not the
// body's heading (SPEC §7: a head-worn camera looks 25 deg off the path in the
// median, a phone is re-aimed now and then).
//
// A differential-drive robot's heading IS its direction of travel, so while
// the camera translates, the yaw rate is the rate of change of the heading of
// the travel direction in a gravity-aligned world frame:
//   world_R_cam[k] = world_R_cam[k-1] * prev_R_curr[k]      (exact chaining; world = first camera)
//   d_level[k]     = robot_from_cam * world_R_cam[k-1] * direction_in_prev[k]
//   heading[k]     = atan2(d_level.y, d_level.x), unwrapped   [rad, + = left]
// robot_from_cam (the mounting) levels the first camera, so d_level is the
// travel direction in a z-up frame fixed to the floor. Looking around changes
// world_R_cam but not d_level, so gaze wander drops out. The swaying of the
// walk (the camera moves left-right once per stride) makes the heading
// oscillate at the stride frequency; the rate is therefore the heading change
// over a centred window of about one stride (`path_window_s`), which cancels a
// periodic sway of that period and has no lag.
// While the camera does not translate (stopped, turning on the spot) there is
// no travel direction: the yaw rate is the camera's net rotation over a
// centred window (`in_place_window_s`) divided by its length. A glance to the
// side and back nets little rotation over the window; a turn on the spot
// accumulates it.
//
//   std::vector<Eigen::Matrix3d> world_R_cam = ChainRotations(motions);
//   TravelHeadings path = TravelHeadingsOf(motions, world_R_cam, robot_from_cam, 0.5);
//   std::vector<double> rate = WindowedRate(times, path.heading_rad, path.valid, 1.0, &rate_valid);
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/geometry/relative_motion.h"

namespace egonav::motion {

// world_R_cam per frame, world = the first frame's camera (optical axes):
// products of prev_R_curr; a step whose rotation was not measured holds the
// previous orientation.
std::vector<Eigen::Matrix3d> ChainRotations(const std::vector<geometry::RelativeMotion>& motions);

struct TravelHeadings {
  std::vector<double> heading_rad;  // unwrapped along the valid samples; 0 where invalid
  std::vector<bool> valid;          // the step translates with a usable horizontal direction
};
// Heading of the direction of travel on the floor (rad, robot frame of the
// first frame, + = left). Valid for steps with a measured, non-stationary
// translation whose levelled unit direction has a horizontal norm of at least
// `min_horizontal_norm` (a mostly vertical step has no heading). Each valid
// heading is unwrapped to within pi of the previous valid one.
TravelHeadings TravelHeadingsOf(const std::vector<geometry::RelativeMotion>& motions,
                                const std::vector<Eigen::Matrix3d>& world_R_cam,
                                const Eigen::Matrix3d& robot_from_cam, double min_horizontal_norm);

// Camera heading (rad, unwrapped): the running sum of the per-step camera yaw
// YawOf(robot_from_cam * prev_R_curr * robot_from_cam^T); steps without a
// measured rotation add nothing.
std::vector<double> CameraHeadings(const std::vector<geometry::RelativeMotion>& motions,
                                   const Eigen::Matrix3d& robot_from_cam);

// Rate of change (unit of `angle` per second) at each sample k by a centred
// difference over the window [t_k - window_s/2, t_k + window_s/2]: the valid
// samples nearest to each end of the window are used (the mean of up to
// `end_samples` valid samples at each end, to average measurement noise), and
// the rate is their difference over their time difference. Invalid
// (*rate_valid = false, rate 0) where the window holds fewer than two valid
// samples or they span less than half the window. window_s = 0 uses the
// neighbouring valid samples.
std::vector<double> WindowedRate(const std::vector<double>& t_s, const std::vector<double>& angle,
                                 const std::vector<bool>& valid, double window_s, int end_samples,
                                 std::vector<bool>* rate_valid);

// A stop between two stretches of travel: frames [begin, end) where
// travel_sign is 0 (stopped, turning on the spot), with travel on both sides.
struct StopTurn {
  size_t begin = 0, end = 0;
  // The body's turn across the stop, rad (+ = left): the camera's turn across
  // it less the change of its gaze offset (camera heading - body heading; the
  // body heading is the travel heading, + pi when backward), each offset the
  // circular mean over the valid path samples within `end_window_s` of the
  // stop. A head's glances while standing change where the camera looks, not
  // where the walker goes next.
  double body_turn_rad = 0;
  // How far the camera's heading ranged over the stop and its two neighbours
  // (max - min), rad: turns on the spot that cancel out (90 deg left, then
  // back) sweep far, glances of a phone little.
  double camera_sweep_rad = 0;
  bool measured = false;  // both offsets had a path sample
};
// Every such stop (travel_sign: +1 forward, -1 backward, 0 neither); stops at
// the start or end of the video have travel on one side only and are left out.
// Step k's travel direction is expressed in camera k-1's frame, so its gaze
// offset is taken against camera_heading[k - 1].
std::vector<StopTurn> StopTurns(const std::vector<double>& t_s, const std::vector<double>& camera_heading,
                                const TravelHeadings& path, const std::vector<int>& travel_sign,
                                double end_window_s);

// How far the camera looks off its direction of travel while walking (SPEC §7:
// a median of 25 deg for a head-worn camera; a phone held ahead of the body
// a few degrees): the median, in degrees, of |camera heading - travel
// heading|, folded onto [0, 90] (stepping back counts as its mirror), over the
// steps with a travel heading whose image-motion rate is at least half of
// `walking_pace_rate` (WalkingPaceRate in motion_pipeline.h; slow steps such
// as a phone swinging round a turn on the spot are left out). The camera
// heading of step k is taken at its start (camera_heading[k - 1]), where its
// travel direction is expressed. NaN with fewer than `min_steps` such steps.
double MedianGazeOffPathDeg(const std::vector<geometry::RelativeMotion>& motions,
                            const std::vector<double>& camera_heading, const TravelHeadings& path,
                            double walking_pace_rate, size_t min_steps = 60);

// The composed yaw rate (rad/s): path_rate where `translating` and the path
// rate is valid, else in_place_rate.
std::vector<double> ComposeYawRate(const std::vector<bool>& translating, const std::vector<double>& path_rate,
                                   const std::vector<bool>& path_valid, const std::vector<double>& in_place_rate);

}  // namespace egonav::motion
