// Episodes in an open folder format, readable with nothing but a JSON parser,
// a CSV reader and an image library. For every exported episode:
//
//   <out_dir>/<episode id>/frames/000000.jpg ...   one JPEG per sample (BGR->standard JPEG colour)
//   <out_dir>/<episode id>/actions.csv             one row per sample (actions_csv.h):
//        frame = sample index (= JPEG number), t_s = the sample's time on the
//        export's grid, i / rate_hz (at rate 0, the frame's own time since the
//        first); the frame shown there is the nearest, whose time since the
//        first sample's is episode.json's source_t_s minus its first (up to
//        half a frame off the grid, as the HDF5's /egonav/t_s); the final
//        label, the robot command (m/s, rad/s) and source "automatic" | "manual"
//   <out_dir>/<episode id>/episode.json            {"format": "egonav-folder", "format_version": 1,
//        "episode": {id, range, instruction, tags, prompts (source frame ranges
//        and the matching sample ranges)}, "rate_hz", "num_samples",
//        "image": {width, height, format, camera (the intrinsics of these
//        images)}, "samples": {"source_frame": [...], "source_t_s": [...]},
//        "robot": {forward_speed_m_s, turn_rate_rad_s}, "provenance":
//        ProvenanceJson (export_common.h): {egonav_version, session_id, source
//        (the video), camera (VO's), extractor, matcher, vo, motion, mounting,
//        gaze_off_path_median_deg, episode, export (these options), image_camera}}
//
// Resampling follows PlanSamples (export_common.h; rate_hz 0 = every frame),
// images CropResize when both width and height are set, else a plain resize to
// `image_width_px` keeping the aspect (0 = native size): the whole picture, not
// the HDF5's 4:3 crop, and a video narrower than 640 px is enlarged to it. Every episode is
// re-read after writing (actions.csv, episode.json, first and last JPEG) and
// the export throws when the check fails. Output policy: StagedOutput.
//
//   ExportFolder(session, *source, "out/folder", {.rate_hz = 30}, progress);
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/dataset/session.h"
#include "core/util/progress.h"
#include "core/video/frame_source.h"

namespace egonav::dataset {

inline constexpr int kFolderFormatVersion = 1;

struct FolderExportOptions {
  double rate_hz = 30.0;     // output sample rate, Hz; 0 = every source frame
  int image_width_px = 640;  // 0 = native width
  int image_height_px = 0;   // 0 = follow the aspect ratio; > 0 (with a width) = centre crop + resize
  int jpeg_quality = 95;     // 1..100
  std::vector<std::string> episode_ids;  // episodes to export; empty = all
  bool overwrite = false;    // replace episode folders in a non-empty output directory
  bool require_instruction = true;  // an episode without an instruction is an error (as in ALOHA export)

  void Check() const;
};
nlohmann::json ToJson(const FolderExportOptions& options);
FolderExportOptions FolderExportOptionsFromJson(const nlohmann::json& j, const std::string& where);

// Returns the episode folders written.
std::vector<std::filesystem::path> ExportFolder(const Session& session, video::FrameSource& source,
                                                const std::filesystem::path& out_dir,
                                                const FolderExportOptions& options = {},
                                                const Progress& progress = {});

}  // namespace egonav::dataset
