// The VO trajectory of an episode as a TUM file (geometry/tum.h): the
// world_from_cam pose of every session frame within the episode, timestamps
// in seconds of the source video, in the VO world (the first processed
// camera's frame, x right, y down, z forward) without metric scale. Loads in
// evo (`evo_traj tum ep000.tum`); compare with ground truth after Sim(3)
// alignment. Comment lines name the session's video, episode and frames.
//
// Refuses to replace an existing file unless `overwrite`; the write itself is
// atomic, and the file is re-read and checked (count, timestamps, positions).
//
//   ExportTum(session, "ep000", "out/ep000.tum");
#pragma once

#include <filesystem>
#include <string>

#include "core/dataset/session.h"

namespace egonav::dataset {

void ExportTum(const Session& session, const std::string& episode_id, const std::filesystem::path& path,
               bool overwrite = false);

}  // namespace egonav::dataset
