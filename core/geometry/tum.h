// TUM RGB-D trajectory files: one pose per line, "t tx ty tz qx qy qz qw",
// T_world_cam with a Hamilton quaternion; '#' lines are comments. Loads in evo.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

namespace egonav::geometry {

struct TimedPose {
  double t_s = 0;  // timestamp in seconds
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
};

std::vector<TimedPose> ReadTum(const std::filesystem::path& path);
// Written atomically; `comment` lines are prefixed with '#'.
void WriteTum(const std::filesystem::path& path, const std::vector<TimedPose>& poses,
              const std::string& comment = "");

// Linear interpolation of translation and slerp of rotation at time t_s; nullopt
// outside [front, back] (poses sorted by time).
std::optional<Eigen::Isometry3d> InterpolatePose(const std::vector<TimedPose>& poses, double t_s);

}  // namespace egonav::geometry
