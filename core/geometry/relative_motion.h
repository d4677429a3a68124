// The motion of the camera from one frame to the next: the quantity VO
// estimates and the motion stage projects onto robot actions (SPEC §3).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/geometry/tum.h"

namespace egonav::geometry {

// dT_k = prev_from_curr: the pose of the current camera expressed in the
// previous camera's optical frame (x right, y down, z forward). Walking forward
// gives a direction with positive z; a left turn a positive rotation about -y.
struct RelativeMotion {
  double t_s = 0;   // timestamp of the current frame, seconds
  double dt_s = 0;  // time since the previous frame, seconds (0 for the first frame)
  Eigen::Matrix3d prev_R_curr = Eigen::Matrix3d::Identity();
  // Unit direction of the camera's translation, in the previous camera frame;
  // zero when not known (monocular VO has no scale, so only the direction is kept).
  Eigen::Vector3d direction_in_prev = Eigen::Vector3d::Zero();
  bool rotation_valid = false;     // prev_R_curr was measured
  bool translation_valid = false;  // direction_in_prev was measured (enough parallax)
  // The camera is known not to translate (standing still or turning on the
  // spot): translation zero to within what was measured; rotation may be valid.
  bool stationary = false;
  // How fast the scene moved in the image because of the translation: the
  // transverse parallax built up over the keyframe interval (derotated, each
  // point's divided by the sine of its angle to the travel direction: see
  // vo::TransverseParallaxPx) over its duration, pixels per second at VO
  // resolution; 0 = not measured. It is the focal length times speed over
  // scene range. Monocular VO has no metric speed, but at the depths of one
  // room this tracks walking speed (a speed proxy for the motion stage),
  // whether the walker looks ahead, where the plain parallax is small, or
  // to the side. VO's scale chain (vo::VoOptions::speed_chain) then fuses
  // each interval's rate with the baseline ratios to its neighbours measured
  // on shared points, so the value is consistent along a walk even where the
  // view's depth changes or parallax is low.
  double parallax_rate_px_s = 0;
};

// Exact relative motions from ground-truth poses (sim, or a supplied TUM
// trajectory). A step slower than `stationary_speed_m_s` is marked stationary.
std::vector<RelativeMotion> RelativeMotionsFromPoses(const std::vector<TimedPose>& poses,
                                                     double stationary_speed_m_s = 0.05);

}  // namespace egonav::geometry
