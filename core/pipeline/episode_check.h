// `egonav episodes`: reads Mobile-ALOHA episode files (robot-collected, or
// egonav's own exports) as co-training will, and says what each holds and what
// would trouble a training run that mixes them: a file that cannot be read, a
// missing camera, images that do not decode, no instruction, non-finite
// actions or joint positions, and files of one set that disagree (cameras,
// image size, qpos width; warnings: a loader may be set up for either).
//
//   std::vector<EpisodeCheck> checks = CheckAlohaEpisodes(AlohaEpisodeFiles({"robot/hdf5"}), "cam_high");
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/dataset/export_hdf5.h"
#include "core/util/progress.h"

namespace egonav::pipeline {

struct EpisodeCheck {
  std::filesystem::path path;
  std::optional<dataset::AlohaEpisode> episode;  // absent when the file could not be read
  std::string error;                             // why it could not ("" when it was)
  std::vector<std::string> warnings;             // what a training run would trip over
  double linear_min_m_s = 0, linear_max_m_s = 0, angular_min_rad_s = 0, angular_max_rad_s = 0;  // base_action
};

// The files named, and the *.hdf5 files directly inside the folders named
// (in name order); throws Error for a path that does not exist or a folder without any.
std::vector<std::filesystem::path> AlohaEpisodeFiles(const std::vector<std::filesystem::path>& inputs);

// Checks each file, then adds to each the ways it differs from the first readable one.
// `progress` counts files; a cancel (checked at every image) throws Cancelled.
std::vector<EpisodeCheck> CheckAlohaEpisodes(const std::vector<std::filesystem::path>& files,
                                             const std::string& camera = "cam_high", const Progress& progress = {});

nlohmann::json ToJson(const EpisodeCheck& check);
// "episode_0.hdf5: 600 samples, cam_high 480x640x3 (gzip 1), qpos 14, linear -0.30..0.65 m/s, ..."
std::string ToText(const EpisodeCheck& check);

}  // namespace egonav::pipeline
