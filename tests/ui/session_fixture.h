// A synthetic session with known motion: walking straight ahead, a left turn
// in frames [turn_begin, turn_end), standing still at the end. Automatic
// labels are computed by the real motion pipeline (RecomputeAutomaticLabels).
#pragma once

#include <cmath>

#include <Eigen/Geometry>

#include "core/dataset/session.h"
#include "core/geometry/camera.h"
#include "ui/model/document.h"

namespace egonav::ui::testing {

struct SyntheticSpec {
  int64_t frames = 600;
  double fps = 60;
  int64_t turn_begin = 200, turn_end = 320;  // left turn at 1 rad/s
  int64_t stop_begin = 480;                  // stationary from here
  std::string video_path = "/nonexistent/walk.mp4";
};

inline dataset::Session MakeSession(const SyntheticSpec& spec = {}) {
  dataset::Session s;
  s.egonav_version = "test";
  s.source.path = spec.video_path;
  s.source.width = 640;
  s.source.height = 360;
  s.source.fps = spec.fps;
  s.source.frame_count = spec.frames;
  s.camera = geometry::CameraFromHorizontalFov(640, 360, geometry::kPhoneMainCameraHfovDeg);
  s.motion.estimate_mounting = false;
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  for (int64_t k = 0; k < spec.frames; ++k) {
    dataset::FrameRecord f;
    f.index = k;
    f.t_s = k / spec.fps;
    auto& m = f.motion;
    m.t_s = f.t_s;
    m.dt_s = k == 0 ? 0 : 1 / spec.fps;
    const bool turning = k >= spec.turn_begin && k < spec.turn_end;
    const bool still = k >= spec.stop_begin;
    // Left turn = positive rotation about -y (camera y points down).
    if (turning) m.prev_R_curr = Eigen::AngleAxisd(1.0 / spec.fps, -Eigen::Vector3d::UnitY()).toRotationMatrix();
    m.rotation_valid = k > 0;
    m.translation_valid = k > 0 && !still;
    m.stationary = still;
    if (m.translation_valid) m.direction_in_prev = Eigen::Vector3d::UnitZ();
    f.vo.status = still ? vo::FrameStatus::kStationary : vo::FrameStatus::kOk;
    f.vo.keypoints = 500;
    f.vo.matches = 300;
    f.vo.inliers = 250;
    f.vo.inlier_ratio = 250.0 / 300.0;
    f.vo.keyframe = std::max<int64_t>(0, k - 5);
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = m.prev_R_curr;
    if (m.translation_valid) step.translation() = m.direction_in_prev / spec.fps;
    world_from_cam = world_from_cam * step;
    f.world_from_cam = world_from_cam;
    s.frames.push_back(f);
  }
  dataset::Episode ep;
  ep.id = "ep000";
  ep.range = {0, spec.frames};
  ep.instruction = "Walk to the door.";
  s.episodes.push_back(ep);
  dataset::RecomputeAutomaticLabels(s);
  return s;
}

inline motion::Action A(motion::Linear l, motion::Angular a) { return {l, a}; }
inline const motion::Action kForward{motion::Linear::kForward, motion::Angular::kStraight};
inline const motion::Action kForwardLeft{motion::Linear::kForward, motion::Angular::kLeft};
inline const motion::Action kStop{motion::Linear::kStop, motion::Angular::kStraight};
inline const motion::Action kBackRight{motion::Linear::kBackward, motion::Angular::kRight};

// MakeSession's session as a document saved at `path` (its file on disk).
inline Document SavedDocument(const std::filesystem::path& path) {
  Document doc;
  doc.session = MakeSession();
  doc.path = path;
  doc.Save();
  return doc;
}

}  // namespace egonav::ui::testing
