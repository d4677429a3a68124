// Per-frame results of visual odometry.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "core/geometry/relative_motion.h"

namespace egonav::vo {

// What VO could say about a frame. An expected outcome, not an error.
enum class FrameStatus {
  kOk,            // rotation and translation direction measured
  kLowParallax,   // rotation measured; baseline still too small for a translation direction
  kPureRotation,  // camera turned on the spot: rotation measured, no translation
  kStationary,    // camera stood still: neither rotation nor translation to speak of
  kFailed,        // too few matches/inliers: nothing measured (never invented)
};
const char* ToString(FrameStatus status);          // "ok", "low_parallax", ...
FrameStatus FrameStatusFromString(const std::string& name);  // throws Error on unknown names

struct FrameDiagnostics {
  int keypoints = 0;        // keypoints detected in this frame
  int matches = 0;          // matches to the reference keyframe
  int inliers = 0;          // inliers of the model that decided the status
  double inlier_ratio = 0;  // inliers / matches
  double parallax_px = 0;   // median derotated parallax to the keyframe, pixels at VO resolution
  int64_t keyframe = -1;    // frame index of the keyframe this frame was matched to
  FrameStatus status = FrameStatus::kFailed;
  // False for a frame that VoOptions::frame_stride skipped: no features, no
  // matches; its rotation is interpolated between the measured frames around
  // it and it shares their interval's status and translation direction.
  bool measured = true;
};

struct VoFrame {
  int64_t index = 0;  // frame index in the source video
  double t_s = 0;     // timestamp, seconds
  FrameDiagnostics diagnostics;
  geometry::RelativeMotion motion;  // from the previous frame to this one
  // Camera pose in the VO world (the first camera's frame). Translation has no
  // metric scale: documented in visual_odometry.h.
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
};

}  // namespace egonav::vo
