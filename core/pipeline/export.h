// `egonav export`: a processed session -> episodes in the formats robot-learning
// code loads. Layout under the output folder:
//   hdf5/episode_<i>.hdf5   Mobile-ALOHA / CobotMagic (core/dataset/export_hdf5.h)
//   folder/<episode id>/    open folder format (core/dataset/export_folder.h)
//   tum/<episode id>.tum    VO trajectory (core/dataset/export_tum.h)
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/dataset/export_folder.h"
#include "core/dataset/export_hdf5.h"
#include "core/dataset/session.h"
#include "core/pipeline/export_manifest.h"
#include "core/util/progress.h"

namespace egonav::pipeline {

inline constexpr double kMaxExportRateHz = 1000;  // past any robot or phone: a typo

struct ExportOptions {
  std::set<std::string> formats = {"hdf5", "folder", "tum"};  // any of these three
  std::vector<std::string> episode_ids;                         // empty = all
  double rate_hz = 30.0;        // resampling rate of hdf5 and folder exports, Hz (0 ... kMaxExportRateHz)
  bool overwrite = false;       // replace earlier exports in the output folder
  std::string video_override;   // the source video, when it moved since processing
  // The video's bytes differ from the file processed, but it is the same
  // recording, remuxed or re-encoded: accepted when RecordingDifferences finds
  // none (egonav export --same-recording).
  bool same_recording = false;
  dataset::AlohaExportOptions aloha;    // rate, ids and overwrite are set from the fields above
  dataset::FolderExportOptions folder;  // idem

  void Check() const;
};

// Parses "hdf5,folder,tum"; throws Error on unknown names.
std::set<std::string> ParseFormats(const std::string& list);

// The session's video, or `override` when given; throws Error with a hint when
// the video is missing (moved since processing), or when it is not the one
// processed (OtherVideoThanProcessed).
// With `same_recording`, a file of other bytes passes RecordingDifferences instead.
std::filesystem::path LocateSourceVideo(const dataset::Session& session, const std::string& override_path,
                                        bool same_recording = false);
// Why `video` is not the file the session was processed from (its
// fingerprint differs), or "" when it is or the session does not say.
std::string OtherVideoThanProcessed(const dataset::Session& session, const std::filesystem::path& video);
// Whether `video`, whose bytes differ from the file processed, can stand for
// it as the same recording (remuxed or re-encoded): the user says so, and
// what can be checked must agree: the size after rotation, the rotation,
// where the container gives a frame count that it holds the frames labelled,
// and, for sessions that kept thumbnails of their frames (schema 5,
// SourceVideo::content), the picture on up to 8 of those frames (decoded,
// within video::kSamePictureMaxDifference grey levels, and not offset by a
// frame or two; the rotation tag is then not compared, since a re-encode
// turns the frames upright). Older sessions are checked on metadata alone,
// where two recordings alike in size and length pass. Returns what differs ("frame count 1800 (this file: 1200)"), "" when
// nothing does. Throws Error naming the file when it cannot be opened as a video.
// `on_sample(done, total)` after each frame compared (a progress line; it may
// throw Cancelled).
std::string RecordingDifferences(const dataset::Session& session, const std::filesystem::path& video,
                                 const std::function<void(int, int)>& on_sample = {});
// Why `video` cannot stand for the session's video whatever the user says,
// "" when it may: a folder of images where a video file was processed; for a
// session made from an image folder (no fingerprint: known by its picture
// alone), RecordingDifferences. The latter decodes frames: as slow as it.
std::string CannotStandFor(const dataset::Session& session, const std::filesystem::path& video,
                           const std::function<void(int, int)>& on_sample = {});

// What the export will do that its user may not mean, before it runs: a rate
// 1.5 times the video's frame rate or more repeats every frame in the hdf5 and
// folder formats; episodes that overlap export their shared frames twice.
// Given the folder exported into, also what the export leaves there that no
// longer matches the session: files of a format or episode not exported now,
// written when the episode spanned other frames.
std::vector<std::string> ExportWarnings(const dataset::Session& session, const ExportOptions& options,
                                        const std::filesystem::path& out_dir = {});

// The id of the episode an exported `hdf5/episode_<i>.hdf5` holds: the
// session's i-th (HDF5 files are named by position, the ALOHA loaders'
// convention, folders and TUM files by id); "" for any other path.
std::string EpisodeOfHdf5File(const dataset::Session& session, const std::filesystem::path& path);

// Throws Error naming `out_dir` when `manifest` (its egonav_export.json, as
// ReadExportManifest gives it) is another session's: no export of this one
// goes there, --overwrite or not. ExportSession checks it first.
void RefuseAnotherSessionsFolder(const dataset::Session& session, const std::filesystem::path& out_dir,
                                 const std::optional<ExportManifest>& manifest);

// Returns the files and folders written, under `out_dir` as given (a relative
// folder gives relative paths). Progress stages are the formats ("hdf5", "folder").
std::vector<std::filesystem::path> ExportSession(const dataset::Session& session,
                                                 const std::filesystem::path& out_dir,
                                                 const ExportOptions& options, const Progress& progress = {});

// A session from a path that is either a session JSON or a `process` output folder.
dataset::Session LoadSessionFrom(const std::filesystem::path& path);

}  // namespace egonav::pipeline
