#include "core/dataset/export_tum.h"

#include <cmath>

#include "core/dataset/episodes.h"
#include "core/geometry/tum.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace egonav::dataset {

void ExportTum(const Session& session, const std::string& episode_id, const std::filesystem::path& path,
               bool overwrite) {
  const Episode& episode = session.episodes[FindEpisode(session, episode_id)];
  if (episode_id.find('/') != std::string::npos || episode_id == "." || episode_id == "..")
    throw Error("tum export", episode_id, "episode id cannot be used as a file name");
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !overwrite)
    throw Error("tum export", path.string(),
                "file exists; choose another path or overwrite it (egonav export --overwrite)");
  std::vector<geometry::TimedPose> poses;
  for (const FrameRecord& f : session.frames)
    if (episode.range.Contains(f.index)) poses.push_back({f.t_s, f.world_from_cam});
  if (poses.empty()) throw Error("tum export", episode_id, "episode holds no frames of the session");
  std::string comment = "egonav VO trajectory (no metric scale), world = first processed camera\n";
  comment += "video: " + session.source.path + "\n";
  comment += "episode: " + episode.id + " frames [" + std::to_string(episode.range.begin) + ", " +
             std::to_string(episode.range.end) + ")\n";
  comment += "t tx ty tz qx qy qz qw";
  // Checked before it takes the file's name: a file that fails the check is
  // not left in place (nor the file it would have replaced lost).
  AtomicFile file(path);
  std::vector<geometry::TimedPose> back;
  try {
    geometry::WriteTum(file.temp_path(), poses, comment);
    back = geometry::ReadTum(file.temp_path());  // the check below
  } catch (const Error& e) {
    throw Error("tum export", path.string(), e.problem());  // named as the file it is for
  }

  // Check what was written: the writer rounds to 1e-6 s and 1e-9 units.
  auto fail = [&](const std::string& problem) {
    throw Error("tum export", path.string(), "check after writing failed: " + problem);
  };
  if (back.size() != poses.size())
    fail("holds " + std::to_string(back.size()) + " poses, wrote " + std::to_string(poses.size()));
  for (size_t k = 0; k < poses.size(); ++k) {
    if (std::abs(back[k].t_s - poses[k].t_s) > 1e-5) fail("timestamp of pose " + std::to_string(k) + " differs");
    if ((back[k].world_from_cam.translation() - poses[k].world_from_cam.translation()).norm() > 1e-6)
      fail("position of pose " + std::to_string(k) + " differs");
  }
  file.Commit();
}

}  // namespace egonav::dataset
