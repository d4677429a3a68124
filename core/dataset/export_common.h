// Pieces shared by the exporters (ALOHA HDF5, open folder): the output
// directory policy, resampling an episode to a fixed rate, reading the frames
// of an episode from a FrameSource, and the provenance every export records.
//
// Output policy (StagedOutput):
//   - everything is written into a hidden staging directory next to `out_dir`
//     (same file system) and moved into place by Commit(); an error or a
//     cancellation before Commit() leaves nothing behind;
//   - `out_dir` missing or empty: the staging directory is renamed onto it in
//     one step, so the whole export appears at once or not at all;
//   - `out_dir` exists and is not empty: refused unless `overwrite`; with
//     overwrite each top-level entry the export writes replaces its namesake by
//     rename (a directory: the old one is renamed aside, then deleted); other
//     entries are left alone.
//
//   StagedOutput out(dir, options.overwrite, "aloha export");
//   WriteHdf5(out.StagedFile("episode_0.hdf5"));   // "...hdf5.unfinished", plus re-read checks
//   out.Commit();                                   // renamed "episode_0.hdf5", moved into place
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/dataset/session.h"
#include "core/video/frame_source.h"

namespace egonav::dataset {

class StagedOutput {
 public:
  // Throws Error naming `out_dir` when it cannot be created or written, is not
  // a directory, or is not empty while `overwrite` is false.
  StagedOutput(std::filesystem::path out_dir, bool overwrite, std::string what);
  ~StagedOutput();  // removes the staging directory unless committed
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  const std::filesystem::path& staging() const { return staging_; }
  // Where to write the file `name` in the staging directory: `name` +
  // kUnfinishedSuffix, which Commit() takes off. A killed export then leaves
  // no "episode_0.hdf5" beside the export's files, which loaders that walk
  // every folder for *.hdf5 (ACT's find_all_hdf5) had picked up, half written.
  std::filesystem::path StagedFile(const std::string& name);
  static constexpr const char* kUnfinishedSuffix = ".unfinished";
  const std::filesystem::path& out_dir() const { return out_dir_; }
  // True when `out_dir/name` exists already (it will be replaced by Commit()).
  bool Replaces(const std::string& name) const;
  void Commit();

 private:
  std::filesystem::path out_dir_, staging_;
  std::string what_;
  bool merge_ = false;  // out_dir is not empty: move entries one by one
  bool committed_ = false;
  std::vector<std::string> unfinished_;  // names StagedFile handed out
};

// One output sample of an episode.
struct EpisodeSample {
  size_t position = 0;  // into Session::frames
  int64_t frame = 0;    // source frame index
  double t_s = 0;       // source timestamp, seconds
};

// Resampling rule: sample i takes the session frame (within the episode) whose
// timestamp is nearest to t0 + i / rate_hz, ties (within 1 µs) going to the earlier frame; t0
// is the timestamp of the episode's first frame and samples run while
// t0 + i / rate_hz <= the last frame's timestamp (+1 µs). A rate above the
// video's repeats frames, below it drops frames. rate_hz = 0 keeps every frame.
// Throws Error when the episode has no frames in the session.
std::vector<EpisodeSample> PlanSamples(const Session& session, const Episode& episode, double rate_hz);

// Centre crop to the aspect ratio width_px:height_px, then resize to exactly
// that size (INTER_AREA when shrinking, INTER_LINEAR when enlarging). A 16:9
// 1920x1080 frame loses 240 px on each side (1440x1080, 4:3) before becoming
// 640x480. Gray input becomes 3-channel; channel order is kept (BGR in, BGR out).
cv::Mat CropResize(const cv::Mat& image, int width_px, int height_px);
// The window of an `input`-sized image that CropResize keeps.
cv::Rect CropResizeWindow(cv::Size input, int width_px, int height_px);
// The intrinsics of CropResize's output, from `input`'s (the camera of the
// image it is given; distortion, in normalised coordinates, is unchanged).
geometry::CameraIntrinsics CameraAfterCropResize(const geometry::CameraIntrinsics& input, int width_px, int height_px);
// The session's camera at the source video's size (its frames as decoded and
// rotated, before VO shrinks them): what exporters start from.
geometry::CameraIntrinsics SourceCamera(const Session& session);

// Delivers the frames of a FrameSource by source index, decoding sequentially:
// frames between requests are decoded and dropped, a request behind the last
// decoded frame seeks. Repeated requests for the same index reuse the frame.
class FrameCursor {
 public:
  FrameCursor(video::FrameSource& source, std::string where);
  // Throws Error when the source ends or skips past `index`.
  const video::VideoFrame& At(int64_t index);

 private:
  video::FrameSource& source_;
  std::string where_;
  std::optional<video::VideoFrame> current_;
};

// Options selecting which episodes an exporter writes.
// Empty `episode_ids` = all episodes, in session order.
std::vector<const Episode*> SelectEpisodes(const Session& session, const std::vector<std::string>& episode_ids,
                                           const std::string& what);

// Throws Error naming the first episode without an instruction: the exported
// episodes train a language-conditioned policy. `what` prefixes the error.
void RequireInstructions(const std::vector<const Episode*>& episodes, const std::string& what);

// What made an export: egonav version, source video, episode (id, range,
// tags, prompts), the session's extractor/matcher/VO/motion options and
// mounting, and the exporter's own options (but for overwrite and
// episode_ids, which change no episode's content). "camera" is VO's (at VO
// resolution); "image_camera" is that of the exported images.
nlohmann::json ProvenanceJson(const Session& session, const Episode& episode, const nlohmann::json& export_options,
                              const geometry::CameraIntrinsics& image_camera);

}  // namespace egonav::dataset
