#include "core/geometry/relative_motion.h"

namespace egonav::geometry {

std::vector<RelativeMotion> RelativeMotionsFromPoses(const std::vector<TimedPose>& poses,
                                                     double stationary_speed_m_s) {
  std::vector<RelativeMotion> out(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    RelativeMotion& m = out[k];
    m.t_s = poses[k].t_s;
    if (k == 0) {
      m.stationary = true;
      m.rotation_valid = true;
      continue;
    }
    m.dt_s = poses[k].t_s - poses[k - 1].t_s;
    Eigen::Isometry3d prev_from_curr = poses[k - 1].world_from_cam.inverse() * poses[k].world_from_cam;
    m.prev_R_curr = prev_from_curr.rotation();
    m.rotation_valid = true;
    Eigen::Vector3d t = prev_from_curr.translation();
    double speed = m.dt_s > 0 ? t.norm() / m.dt_s : 0.0;
    if (speed < stationary_speed_m_s) {
      m.stationary = true;
      m.translation_valid = true;
    } else {
      m.direction_in_prev = t.normalized();
      m.translation_valid = true;
    }
  }
  return out;
}

}  // namespace egonav::geometry
