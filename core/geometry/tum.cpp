#include "core/geometry/tum.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace egonav::geometry {

std::vector<TimedPose> ReadTum(const std::filesystem::path& path) {
  std::istringstream in(ReadFileBytes(path, "trajectory"));
  std::vector<TimedPose> poses;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double t, tx, ty, tz, qx, qy, qz, qw;
    if (!(fields >> t >> tx >> ty >> tz >> qx >> qy >> qz >> qw))
      throw Error("trajectory", path.string() + ":" + std::to_string(line_no),
                  "expected 8 numbers 't tx ty tz qx qy qz qw'");
    Eigen::Quaterniond q(qw, qx, qy, qz);
    if (q.norm() < 1e-6)
      throw Error("trajectory", path.string() + ":" + std::to_string(line_no), "zero quaternion");
    TimedPose p;
    p.t_s = t;
    p.world_from_cam.linear() = q.normalized().toRotationMatrix();
    p.world_from_cam.translation() = Eigen::Vector3d(tx, ty, tz);
    if (!poses.empty() && t < poses.back().t_s)
      throw Error("trajectory", path.string() + ":" + std::to_string(line_no),
                  "timestamps must not decrease");
    poses.push_back(p);
  }
  if (poses.empty()) throw Error("trajectory", path.string(), "contains no poses");
  return poses;
}

void WriteTum(const std::filesystem::path& path, const std::vector<TimedPose>& poses,
              const std::string& comment) {
  std::string text;
  if (!comment.empty()) {
    std::istringstream lines(comment);
    std::string line;
    while (std::getline(lines, line)) text += "# " + line + "\n";
  }
  char buf[256];
  for (const TimedPose& p : poses) {
    Eigen::Quaterniond q(p.world_from_cam.rotation());
    const Eigen::Vector3d& t = p.world_from_cam.translation();
    std::snprintf(buf, sizeof(buf), "%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.t_s, t.x(),
                  t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    text += buf;
  }
  WriteFileAtomic(path, text);
}

std::optional<Eigen::Isometry3d> InterpolatePose(const std::vector<TimedPose>& poses, double t_s) {
  if (poses.empty() || t_s < poses.front().t_s || t_s > poses.back().t_s) return std::nullopt;
  auto it = std::lower_bound(poses.begin(), poses.end(), t_s,
                             [](const TimedPose& p, double t) { return p.t_s < t; });
  if (it == poses.begin()) return it->world_from_cam;
  const TimedPose& b = *it;
  const TimedPose& a = *(it - 1);
  double span = b.t_s - a.t_s;
  double alpha = span > 0 ? (t_s - a.t_s) / span : 0.0;
  Eigen::Quaterniond qa(a.world_from_cam.rotation()), qb(b.world_from_cam.rotation());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = qa.slerp(alpha, qb).toRotationMatrix();
  out.translation() =
      (1 - alpha) * a.world_from_cam.translation() + alpha * b.world_from_cam.translation();
  return out;
}

}  // namespace egonav::geometry
