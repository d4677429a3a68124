// What an export folder holds: `egonav_export.json`, written by ExportSession
// after each export, names the session's video and, per format, the files and
// folders of its episodes (relative to the export folder) and which episode
// each holds.
//
// It lets an export into a folder that already holds one
//  - refuse when that one is another session's: episode files are named by
//    position and id (episode_0.hdf5, ep000/), which every session shares, so
//    two sessions in one folder would overwrite each other's episodes and
//    leave a mix;
//  - remove what an earlier export of the same session wrote and this one did
//    not (an episode since merged back or removed), when it exports every
//    episode of a format.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace egonav::pipeline {

inline constexpr const char* kExportManifestName = "egonav_export.json";

struct ExportManifest {
  std::string session_id;     // dataset::Session::id; empty for sessions without one
  std::string session_video;  // the session's source video, as the session names it
  int64_t frame_count = 0;    // the session's frames (with the video's name, identifies a moved video)
  // format -> "<format>/<name>" entries, relative to the folder: an episode's
  // file or folder directly inside the format's folder, nothing else.
  std::map<std::string, std::vector<std::string>> files;
  // While an export runs, what it is about to write, in the same form: an
  // export killed part-way leaves the formats it finished to the next one,
  // which reads those that exist as `files` and forgets the rest (listed in
  // `files` at once, they had stayed listed though never written).
  std::map<std::string, std::vector<std::string>> writing;
  // entry -> the id of the episode it holds ("hdf5/episode_1.hdf5" -> "ep002":
  // HDF5 files are numbered by position, which a split or a merge changes).
  // Manifests from before it have none; the next export fills it in from the
  // entries' names and the HDF5 files' egonav_episode_id attributes.
  std::map<std::string, std::string> episode_of;
  // entry -> the source frames [begin, end) of the episode when that entry was
  // written: formats exported at different times can hold different cuts of
  // "the same" episode (ExportWarnings says so). Absent for older entries.
  std::map<std::string, std::array<int64_t, 2>> frames_of;
  // entry -> the sampling rate its images were written at, Hz (hdf5 and
  // folder; 0 = every frame): episodes written at another rate beside it
  // would mix step lengths (ExportWarnings says so). Absent for older entries.
  std::map<std::string, double> rate_of;
};

// The manifest of `export_dir`, or nullopt when it has none. Throws Error
// naming the file when it is not a manifest this version reads, or when an
// entry is not "<format>/<name>" (one that pointed elsewhere would have
// Reconcile remove files outside the folder).
std::optional<ExportManifest> ReadExportManifest(const std::filesystem::path& export_dir);
// Whether `manifest` is of the session with this id, video and frame count.
// When both have an id, the ids decide: two sessions of one video are two
// sessions. Otherwise (a session or an export from before ids), the same
// video file, or (the video moved since, relocated in the studio) a video of
// the same name and frame count.
bool SameSession(const ExportManifest& manifest, const std::string& session_id, const std::string& session_video,
                 int64_t frame_count);
// Writes it atomically.
void WriteExportManifest(const std::filesystem::path& export_dir, const ExportManifest& manifest);

}  // namespace egonav::pipeline
