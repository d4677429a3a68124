#include "core/pipeline/export.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <unistd.h>

#include "core/dataset/export_common.h"
#include "core/dataset/export_tum.h"
#include "core/pipeline/export_manifest.h"
#include "core/pipeline/outputs.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/text.h"
#include "core/video/content_signature.h"
#include "core/video/frame_source.h"

namespace egonav::pipeline {
namespace fs = std::filesystem;

void ExportOptions::Check() const {
  if (formats.empty()) throw Error("export", "--format", "no format chosen (hdf5, folder, tum)");
  if (!(rate_hz >= 0) || !std::isfinite(rate_hz))
    throw Error("export options", "rate_hz", "must be a finite number >= 0 Hz (0: every frame, folder format only)");
  // Robots take actions at tens of Hz and phones film at up to 240 fps: a
  // rate far past both is a typo (1e9 had run out of memory planning samples).
  if (rate_hz > kMaxExportRateHz)
    throw Error("export options", "rate_hz",
                "must be at most " + std::to_string(static_cast<int>(kMaxExportRateHz)) +
                    " Hz (the robot's control rate, typically 30; 0: every frame)");
  // The folder format takes every frame at its own time (documented as
  // rate 0, and refused here for every format); HDF5 episodes keep one rate.
  if (rate_hz == 0 && formats.count("hdf5"))
    throw Error("export options", "rate_hz",
                "0 (every frame) is for the folder format: HDF5 episodes are at one fixed rate, the robot's "
                "(default 30 Hz)");
  aloha.Check();  // before any file is read (rate, ids and overwrite are set from the fields above later)
}

std::set<std::string> ParseFormats(const std::string& list) {
  std::set<std::string> formats;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    // "hdf5, tum" and "HDF5" mean what they say.
    name = Trimmed(name);
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    if (name == "all") {
      formats.insert({"hdf5", "folder", "tum"});
    } else if (name == "hdf5" || name == "folder" || name == "tum") {
      formats.insert(name);
    } else {
      throw Error("export", "--format", "unknown format '" + name + "' (hdf5, folder, tum, all)");
    }
  }
  return formats;
}

fs::path LocateSourceVideo(const dataset::Session& session, const std::string& override_path, bool same_recording) {
  fs::path path = override_path.empty() ? fs::path(session.source.path) : fs::path(override_path);
  if (!fs::exists(path))
    throw Error("video", path.string(),
                override_path.empty()
                    ? "the session's source video is not there (moved?); give its new location with --video"
                    : "does not exist");
  if (const std::string cannot = CannotStandFor(session, path); !cannot.empty())
    throw Error("video", path.string(), cannot);
  const std::string other = OtherVideoThanProcessed(session, path);
  if (other.empty()) return path;
  if (!same_recording)
    throw Error("video", path.string(),
                other + "; its frames would be exported under this session's labels (a remuxed or re-encoded "
                        "copy of the same recording: add --same-recording)");
  if (const std::string differences = RecordingDifferences(session, path); !differences.empty())
    throw Error("video", path.string(), "is not the recording processed as " + session.source.path + ": " + differences);
  return path;
}

std::string RecordingDifferences(const dataset::Session& session, const fs::path& video,
                                 const std::function<void(int, int)>& on_sample) {
  video::VideoReadOptions read;  // as processing read the frames the thumbnails are of
  read.grayscale = true;
  read.resize_width_px = session.camera.width;
  const auto source = video::OpenFrameSource(video, read);
  const video::VideoInfo& info = source->Info();
  const dataset::SourceVideo& processed = session.source;
  std::vector<std::string> differences;
  auto differ = [&](const std::string& what, const std::string& recorded, const std::string& here) {
    differences.push_back(what + " " + recorded + " (this file: " + here + ")");
  };
  if (info.source_width != processed.width || info.source_height != processed.height)
    differ("size", std::to_string(processed.width) + "x" + std::to_string(processed.height),
           std::to_string(info.source_width) + "x" + std::to_string(info.source_height));
  // The rotation tag, where the picture cannot be compared: a re-encode that
  // turned the frames upright (ffmpeg does by default) has none, and the same
  // picture.
  if (processed.content.empty() && info.rotation_deg != processed.rotation_deg)
    differ("rotation", std::to_string(processed.rotation_deg), std::to_string(info.rotation_deg));
  // Fewer frames than were labelled. Not "another count": a session may end
  // early (--max-frames, a damaged tail), and containers miscount (an AVI
  // remux of H.264 with B-frames says twice as many). Nor the frame rate: the
  // session's is measured from the timestamps, the container's is nominal,
  // and they differ for variable-rate phone video.
  if (info.frame_count_hint >= 0 && processed.frame_count > 0 && info.frame_count_hint < processed.frame_count)
    differ("frame count", std::to_string(processed.frame_count), std::to_string(info.frame_count_hint));
  // The pictures, where the session kept thumbnails of them (schema 5): what
  // tells this recording from another of the same size and length.
  if (differences.empty() && !processed.content.empty()) {
    const video::ContentMatch match = video::CompareContent(processed.content, *source, 8, on_sample);
    char text[200];
    if (match.missing_frame >= 0) {
      differences.push_back("frame " + std::to_string(match.missing_frame) + " is not in this file");
    } else if (match.offset_frames != 0) {
      std::snprintf(text, sizeof text,
                    "the picture: frame %lld processed is this file's frame %lld (%d frame%s %s before it), so "
                    "every label would land on another frame",
                    static_cast<long long>(match.offset_frame),
                    static_cast<long long>(match.offset_frame + match.offset_frames), std::abs(match.offset_frames),
                    std::abs(match.offset_frames) == 1 ? "" : "s", match.offset_frames > 0 ? "added" : "dropped");
      differences.push_back(text);
    } else if (match.worst_difference > video::kSamePictureMaxDifference) {
      std::snprintf(text, sizeof text,
                    "the picture: frame %lld differs from the one processed by %.0f grey levels on average (a "
                    "copy of the same recording stays under %.0f)",
                    static_cast<long long>(match.worst_frame), match.worst_difference,
                    video::kSamePictureMaxDifference);
      differences.push_back(text);
    }
  }
  std::string listed;
  for (const std::string& d : differences) listed += (listed.empty() ? "" : ", ") + d;
  return listed;
}

std::string CannotStandFor(const dataset::Session& session, const fs::path& video,
                           const std::function<void(int, int)>& on_sample) {
  std::error_code ec;
  const dataset::SourceVideo& source = session.source;
  if (!source.fingerprint.empty())  // made from a video file
    return fs::is_directory(video, ec)
               ? "is a folder of images, not the video file this session was made from (" + source.path + ")"
               : "";
  if (source.content.empty()) return "";  // a folder's session from before schema 5: nothing to tell by
  // An image folder's session: its frames are known by their picture alone.
  if (const std::string differences = RecordingDifferences(session, video, on_sample); !differences.empty())
    return "is not the recording processed as " + source.path + ": " + differences;
  return "";
}

std::string OtherVideoThanProcessed(const dataset::Session& session, const fs::path& video) {
  std::error_code ec;
  if (session.source.fingerprint.empty() || !fs::is_regular_file(video, ec)) return "";
  if (video::FileFingerprint(video) == session.source.fingerprint) return "";
  return "is not the video this session was made from (its contents differ from those processed as " +
         session.source.path + ": replaced, or another file)";
}

namespace {
// Below: the manifest entry of an episode in a format.
std::string EntryOf(const dataset::Session& session, const std::string& format, const dataset::Episode& episode);

// What this export leaves in `out_dir` that no longer matches the session or
// this export: an entry of a format (or an episode) not exported now, written
// when its episode spanned other frames or of an episode removed since (its
// loader would train on the old cut), or sampled at another rate than the
// episodes written beside it now.
void OutdatedEntries(const dataset::Session& session, const ExportOptions& options, const fs::path& out_dir,
                     std::vector<std::string>& warnings) {
  std::optional<ExportManifest> manifest;
  try {
    manifest = ReadExportManifest(out_dir);
  } catch (const Error&) {
    return;  // ExportSession says what is wrong with it
  }
  // Another session's folder: ExportSession refuses it, and its episodes are
  // no cut of this session's (a warning about them had come before the refusal).
  if (!manifest ||
      !SameSession(*manifest, session.id, session.source.path, static_cast<int64_t>(session.frames.size())))
    return;
  auto rewritten = [&](const std::string& format, const std::string& id) {
    if (!options.formats.count(format)) return false;
    return options.episode_ids.empty() ||
           std::find(options.episode_ids.begin(), options.episode_ids.end(), id) != options.episode_ids.end();
  };
  // What this export writes now, by name: an HDF5 file is named by its
  // episode's place, so after an episode is removed another one's file takes
  // its name, and the manifest read before this export still names the old one.
  std::set<std::string> written_now;
  try {
    for (const dataset::Episode* episode : dataset::SelectEpisodes(session, options.episode_ids, "export"))
      for (const std::string& format : options.formats) written_now.insert(EntryOf(session, format, *episode));
  } catch (const Error&) {
    return;  // ExportSession says what is wrong with the selection
  }
  std::vector<std::string> outdated;
  for (const auto& [entry, frames] : manifest->frames_of) {
    const auto held = manifest->episode_of.find(entry);
    if (held == manifest->episode_of.end() || written_now.count(entry)) continue;
    const auto episode = std::find_if(session.episodes.begin(), session.episodes.end(),
                                      [&](const dataset::Episode& e) { return e.id == held->second; });
    const std::string format = fs::path(entry).begin()->string();
    if (episode == session.episodes.end()) {
      // A removed episode's files stay unless this export writes their format
      // whole (which removes what the session no longer has); they had stayed
      // in silence, for a loader to train on an episode deleted.
      if (options.formats.count(format) && options.episode_ids.empty()) continue;
      outdated.push_back(entry + " holds " + held->second + ", an episode the session no longer has");
      continue;
    }
    if (rewritten(format, episode->id)) {
      // Written now under another name (an HDF5 file is named by its place,
      // and an episode before it was removed): this one is a second copy.
      if (!options.episode_ids.empty())
        outdated.push_back(entry + " holds " + episode->id + ", written now as " + EntryOf(session, format, *episode) +
                           " (an episode before it was removed)");
      continue;
    }
    if (frames[0] == episode->range.begin && frames[1] == episode->range.end) continue;
    outdated.push_back(entry + " holds " + episode->id + " as frames " + std::to_string(frames[0]) + "-" +
                       std::to_string(frames[1] - 1) + ", now " + std::to_string(episode->range.begin) + "-" +
                       std::to_string(episode->range.end - 1));
  }
  // Episodes kept in a format this export writes, sampled at another rate:
  // the folder would mix step lengths (an action chunk's 32 steps spanning
  // 1 s in one episode, 3 s in the next).
  std::map<std::string, std::vector<std::string>> other_rate;  // format -> "entry at R Hz"
  for (const auto& [entry, rate] : manifest->rate_of) {
    const std::string format = fs::path(entry).begin()->string();
    const auto held = manifest->episode_of.find(entry);
    if (!options.formats.count(format) || std::abs(rate - options.rate_hz) < 1e-9) continue;
    if (held != manifest->episode_of.end() && rewritten(format, held->second)) continue;
    if (options.episode_ids.empty()) continue;  // a format written whole replaces them all
    other_rate[format].push_back(entry + " at " + RateText(rate));
  }
  for (const auto& [format, entries] : other_rate) {
    std::string listed;
    for (size_t i = 0; i < entries.size() && i < 3; ++i) listed += (i ? ", " : "") + entries[i];
    if (entries.size() > 3) listed += " and " + std::to_string(entries.size() - 3) + " more";
    warnings.push_back(format + "/ would hold episodes sampled at " + RateText(options.rate_hz) +
                       " (this export) beside others (" + listed +
                       "): one step would span another time in each; export every episode at one rate");
  }
  if (outdated.empty()) return;
  std::string listed;
  for (size_t i = 0; i < outdated.size() && i < 3; ++i) listed += (i ? "; " : "") + outdated[i];
  if (outdated.size() > 3) listed += "; and " + std::to_string(outdated.size() - 3) + " more";
  warnings.push_back("this export leaves files of an earlier cut of its episodes (" + listed +
                     "): export those formats again, all episodes (a format exported whole loses what the session "
                     "no longer has), so that every format holds the same episodes");
}

// A prompt on fewer frames than the export's sampling interval may hold no
// sample: it is then in no exported file (it had vanished in silence).
void PromptsWithoutSamples(const dataset::Session& session, const dataset::Episode& episode, double rate_hz,
                           std::vector<std::string>& warnings) {
  if (episode.prompts.empty()) return;
  std::vector<dataset::EpisodeSample> samples;
  try {
    samples = dataset::PlanSamples(session, episode, rate_hz);
  } catch (const Error&) {
    return;  // the export says what is wrong with the episode
  }
  for (const dataset::PromptSpan& prompt : episode.prompts) {
    const bool sampled = std::any_of(samples.begin(), samples.end(),
                                     [&](const dataset::EpisodeSample& x) { return prompt.range.Contains(x.frame); });
    if (sampled) continue;
    warnings.push_back("episode " + episode.id + ": the prompt '" + prompt.text + "' on frames " +
                       std::to_string(prompt.range.begin) + " to " + std::to_string(prompt.range.end - 1) +
                       " falls between the " + RateText(rate_hz) + " samples, so no exported sample holds it: widen it");
  }
}

// The HDF5's fixed image size (640x480, 4:3) keeps a centre crop: a quarter of
// a 16:9 picture is cut off, which is expected; far more of a portrait
// phone video is (58 % of 9:16), which is said.
void CropWarning(const dataset::Session& session, const dataset::AlohaExportOptions& aloha,
                 std::vector<std::string>& warnings) {
  const cv::Size picture(session.camera.width, session.camera.height);
  if (picture.width <= 0 || picture.height <= 0) return;
  const cv::Rect kept = dataset::CropResizeWindow(picture, aloha.image_width_px, aloha.image_height_px);
  const double kept_share = static_cast<double>(kept.area()) / picture.area();
  if (kept_share >= 0.7) return;
  char text[320];
  std::snprintf(text, sizeof text,
                "the HDF5 images (%dx%d, the robot camera's shape) keep a centre crop of %.0f %% of the %dx%d "
                "picture (%s cut off): walks filmed in landscape keep three quarters",
                aloha.image_width_px, aloha.image_height_px, 100 * kept_share, picture.width, picture.height,
                kept.height < picture.height ? "its top and bottom" : "its sides");
  warnings.push_back(text);
}
}  // namespace

std::vector<std::string> ExportWarnings(const dataset::Session& session, const ExportOptions& options,
                                        const fs::path& out_dir) {
  std::vector<std::string> warnings;
  if (!out_dir.empty()) OutdatedEntries(session, options, out_dir, warnings);
  const bool samples_images = options.formats.count("hdf5") || options.formats.count("folder");
  const double fps = session.source.fps;
  // Half as many samples again as frames: a resampling to a slightly higher
  // rate (30 Hz from 25 fps) repeats a frame now and then, which is the
  // rate's purpose; a rate far above the video's only multiplies the data.
  if (samples_images && fps > 0 && options.rate_hz >= fps * 1.5) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "the export rate %g Hz is above the video's %g fps: each frame is written %.1f times on "
                  "average (a rate at or below %g Hz writes each frame at most once)",
                  options.rate_hz, fps, options.rate_hz / fps, fps);
    warnings.push_back(text);
  }
  if (options.formats.count("hdf5")) CropWarning(session, options.aloha, warnings);
  // Episodes may overlap (one made from a selection inside another); their
  // shared frames are then in the dataset twice, which is said.
  std::vector<const dataset::Episode*> episodes;
  try {
    episodes = dataset::SelectEpisodes(session, options.episode_ids, "export");
  } catch (const Error&) {
    return warnings;  // ExportSession says what is wrong with the selection
  }
  if (samples_images)
    for (const dataset::Episode* episode : episodes) PromptsWithoutSamples(session, *episode, options.rate_hz, warnings);
  for (size_t i = 0; i < episodes.size(); ++i)
    for (size_t j = i + 1; j < episodes.size(); ++j) {
      const dataset::FrameRange a = episodes[i]->range, b = episodes[j]->range;
      const int64_t first = std::max(a.begin, b.begin), end = std::min(a.end, b.end);
      if (first < end)
        warnings.push_back("episodes " + episodes[i]->id + " and " + episodes[j]->id + " share frames " +
                           std::to_string(first) + " to " + std::to_string(end - 1) +
                           ", which are exported in both");
    }
  return warnings;
}

std::string EpisodeOfHdf5File(const dataset::Session& session, const fs::path& path) {
  const std::string name = path.filename().string();
  if (path.parent_path().filename() != "hdf5" || name.rfind("episode_", 0) != 0) return "";
  size_t index = 0;
  const auto [end, error] = std::from_chars(name.data() + 8, name.data() + name.size(), index);
  if (error != std::errc() || std::string(end) != ".hdf5" || index >= session.episodes.size()) return "";
  return session.episodes[index].id;
}

dataset::Session LoadSessionFrom(const fs::path& path) {
  if (fs::is_directory(path)) {
    if (!IsCompleteOutput(path))
      throw Error("session", path.string(), "folder has no " + std::string(kSessionFileName));
    return dataset::LoadSession(path / kSessionFileName);
  }
  return dataset::LoadSession(path);
}

namespace {

using WrittenByFormat = std::map<std::string, std::vector<fs::path>>;

// Writes the formats into `out_dir`, which ExportSession has made and found
// writable; `written` holds each format's files as it finishes (also when a
// later one fails).
// `format_done` is called after each format is in place.
void ExportInto(const dataset::Session& session, const fs::path& out_dir, const fs::path& video,
                const ExportOptions& options, const Progress& progress, WrittenByFormat& written,
                const std::function<void()>& format_done) {
  if (options.formats.count("hdf5")) {
    dataset::AlohaExportOptions aloha = options.aloha;
    aloha.rate_hz = options.rate_hz;
    aloha.episode_ids = options.episode_ids;
    aloha.overwrite = options.overwrite;
    auto source = video::OpenFrameSource(video);
    written["hdf5"] = dataset::ExportAloha(session, *source, out_dir / "hdf5", aloha, progress);
    format_done();
  }
  if (options.formats.count("folder")) {
    dataset::FolderExportOptions folder = options.folder;
    folder.rate_hz = options.rate_hz;
    folder.episode_ids = options.episode_ids;
    folder.overwrite = options.overwrite;
    auto source = video::OpenFrameSource(video);
    written["folder"] = dataset::ExportFolder(session, *source, out_dir / "folder", folder, progress);
    format_done();
  }
  if (options.formats.count("tum")) {
    EnsureWritableDirectory(out_dir / "tum", "export");
    for (const dataset::Episode* episode : dataset::SelectEpisodes(session, options.episode_ids, "tum export")) {
      fs::path file = out_dir / "tum" / (episode->id + ".tum");
      dataset::ExportTum(session, episode->id, file, options.overwrite);
      written["tum"].push_back(file);
    }
  }
}

// The manifest entry of `episode` in `format`: hdf5/episode_<place>.hdf5,
// folder/<id>, tum/<id>.tum.
std::string EntryOf(const dataset::Session& session, const std::string& format, const dataset::Episode& episode) {
  if (format == "hdf5") return "hdf5/" + dataset::AlohaFileName(session, episode.id);
  if (format == "folder") return "folder/" + episode.id;
  return "tum/" + episode.id + ".tum";
}

bool Lists(const std::optional<ExportManifest>& manifest, const std::string& format, const std::string& entry) {
  if (!manifest) return false;
  const auto it = manifest->files.find(format);
  return it != manifest->files.end() && std::find(it->second.begin(), it->second.end(), entry) != it->second.end();
}

// Without overwrite, what an exporter would refuse once the formats before it
// had been written (a TUM file after minutes of HDF5): refused first, so that
// a refused export writes nothing.
void RefuseEarlierExports(const dataset::Session& session, const std::vector<const dataset::Episode*>& episodes,
                          const fs::path& out_dir, const std::optional<ExportManifest>& previous,
                          const ExportOptions& options) {
  if (options.overwrite) return;
  std::error_code ec;
  for (const char* format : {"hdf5", "folder"}) {
    const fs::path dir = out_dir / format;
    if (!options.formats.count(format) || !fs::is_directory(dir, ec) || fs::is_empty(dir, ec)) continue;
    std::vector<std::string> others;  // what no export of this session wrote
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (!Lists(previous, format, std::string(format) + "/" + name)) others.push_back(name);
    }
    std::sort(others.begin(), others.end());
    if (others.empty())
      throw Error("export", dir.string(),
                  "holds an earlier export; choose a new folder or replace it (egonav export --overwrite); nothing "
                  "was written");
    std::string listed;
    for (size_t i = 0; i < others.size() && i < 3; ++i) listed += (i ? ", " : "") + others[i];
    if (others.size() > 3) listed += ", ...";
    // Robot episodes are named episode_<i>.hdf5 as ours are: --overwrite
    // could add beside them only where no name is shared, which is said.
    std::string clash;
    for (const dataset::Episode* episode : episodes) {
      const std::string name = fs::path(EntryOf(session, format, *episode)).filename().string();
      if (std::binary_search(others.begin(), others.end(), name)) {
        clash = name;
        break;
      }
    }
    if (!clash.empty())
      throw Error("export", dir.string(),
                  "holds files no export of this session wrote (" + listed + "), " + clash +
                      " among them, a name this export writes (HDF5 files are numbered by the episode's place), "
                      "so no export replaces it, --overwrite or not; keep robot-collected episodes in a folder "
                      "of their own, or export into another folder; nothing was written");
    throw Error("export", dir.string(),
                "holds files no export of this session wrote (" + listed + "); --overwrite adds this session's "
                "episodes beside them, and refuses to replace any of them; nothing was written");
  }
  if (!options.formats.count("tum")) return;
  for (const dataset::Episode* episode : episodes) {
    const fs::path file = out_dir / "tum" / (episode->id + ".tum");
    if (fs::exists(file, ec))
      throw Error("export", file.string(),
                  "exists; choose a new folder or replace it (egonav export --overwrite); nothing was written");
  }
}

// The episode a manifest entry of `out_dir` holds: as the manifest says, else
// (a manifest from before it said) from the entry's name (folder/<id>,
// tum/<id>.tum) or the HDF5 file's egonav_episode_id; "" when unknown.
std::string HeldEpisode(const ExportManifest* manifest, const fs::path& out_dir, const std::string& entry) {
  if (manifest)
    if (auto it = manifest->episode_of.find(entry); it != manifest->episode_of.end()) return it->second;
  const fs::path p(entry);
  const std::string format = p.begin()->string();
  if (format == "folder") return p.filename().string();
  if (format == "tum" && p.extension() == ".tum") return p.stem().string();
  std::error_code ec;
  if (format != "hdf5" || !fs::is_regular_file(out_dir / p, ec)) return "";
  try {
    return dataset::ReadEgonavEpisodeId(out_dir / p);
  } catch (const Error&) {
    return "";  // not readable: nothing known of it
  }
}

// Whether the file or folder at a manifest entry is egonav's to replace or
// remove: an HDF5 file must carry an egonav_episode_id (a robot's episode
// copied over one of ours has none); nothing there is nothing to lose.
bool OursToReplace(const fs::path& out_dir, const std::string& entry) {
  std::error_code ec;
  if (!fs::exists(out_dir / entry, ec)) return true;
  if (fs::path(entry).begin()->string() != "hdf5") return true;
  try {
    return !dataset::ReadEgonavEpisodeId(out_dir / entry).empty();
  } catch (const Error&) {
    return false;  // not even HDF5: not a file an export wrote
  }
}

// An export replaces only what an export of this session wrote (the
// manifest lists it): robot-collected episode_<i>.hdf5 files put beside ours
// for co-training, or anything else of that name, stay, --overwrite included.
void RefuseReplacingOthersFiles(const dataset::Session& session, const std::vector<const dataset::Episode*>& episodes,
                                const std::optional<ExportManifest>& previous, const fs::path& out_dir,
                                const ExportOptions& options) {
  std::error_code ec;
  for (const std::string& format : options.formats)
    for (const dataset::Episode* episode : episodes) {
      const std::string entry = EntryOf(session, format, *episode);
      if (!fs::exists(out_dir / entry, ec)) continue;
      if (!Lists(previous, format, entry))
        throw Error("export", (out_dir / entry).string(),
                    "was not written by an export of this session (" + std::string(kExportManifestName) +
                        " does not list it), so no export replaces it, with --overwrite or without; move it away "
                        "or export into another folder; nothing was written");
      if (!OursToReplace(out_dir, entry))
        throw Error("export", (out_dir / entry).string(),
                    "is not an episode file egonav wrote (it has no egonav_episode_id: another file was put in "
                    "its place), so no export replaces it; move it away or export into another folder; nothing "
                    "was written");
    }
}

// A partial export writes each episode's HDF5 file by its place in the
// session. After a split or merge since the last export, that file can hold
// another episode, one this export would leave without an HDF5 file: refused,
// also with --overwrite, which replaces earlier exports of the same episodes.
void RefuseReplacingAnotherEpisode(const dataset::Session& session, const std::vector<const dataset::Episode*>& episodes,
                                   const std::optional<ExportManifest>& previous, const fs::path& out_dir,
                                   const ExportOptions& options) {
  if (!options.formats.count("hdf5") || options.episode_ids.empty()) return;  // a full export renumbers all
  auto exported = [&](const std::string& id) {
    return std::any_of(episodes.begin(), episodes.end(), [&](const dataset::Episode* e) { return e->id == id; });
  };
  auto in_session = [&](const std::string& id) {
    return std::any_of(session.episodes.begin(), session.episodes.end(),
                       [&](const dataset::Episode& e) { return e.id == id; });
  };
  for (const dataset::Episode* episode : episodes) {
    const std::string entry = EntryOf(session, "hdf5", *episode);
    const std::string held = HeldEpisode(previous ? &*previous : nullptr, out_dir, entry);
    if (held.empty() || held == episode->id || exported(held) || !in_session(held)) continue;
    throw Error("export", (out_dir / entry).string(),
                "holds episode " + held + ", which exporting " + episode->id + " would replace (HDF5 files are "
                "numbered by the episode's place in the session, and a split or merge since the last export moved "
                "them); export every episode (no --episodes) to renumber the files, or add " + held +
                " to --episodes; nothing was written");
  }
}

std::string RelativeTo(const fs::path& dir, const fs::path& path) {
  return fs::absolute(path).lexically_relative(fs::absolute(dir)).generic_string();
}

// The previous manifest (or a new one) as this session's: its entries, and
// the session's id, video and frame count.
ExportManifest ManifestOf(const std::optional<ExportManifest>& previous, const dataset::Session& session) {
  ExportManifest m = previous ? *previous : ExportManifest{};
  // A session from before ids, accepted as the folder's by its video, keeps
  // the folder's id: the folder stays closed to other sessions of that video.
  m.session_id = session.id.empty() && previous ? previous->session_id : session.id;
  m.session_video = session.source.path;
  m.frame_count = static_cast<int64_t>(session.frames.size());
  return m;
}

// What `entry` holds, in the manifest: its episode, that episode's frames
// and, for image formats, the rate it is sampled at.
void NoteEntry(ExportManifest& m, const std::string& format, const std::string& entry, const dataset::Episode& episode,
               double rate_hz) {
  m.episode_of[entry] = episode.id;
  m.frames_of[entry] = {episode.range.begin, episode.range.end};
  if (format != "tum") m.rate_of[entry] = rate_hz;
}

// The manifest while the export runs: also what it is about to write, so that
// an export killed part-way leaves the formats it finished listed as its own
// (no export replaces what no manifest lists).
ExportManifest WithPlannedEntries(const std::optional<ExportManifest>& previous, const dataset::Session& session,
                                  const std::vector<const dataset::Episode*>& episodes, const ExportOptions& options) {
  ExportManifest m = ManifestOf(previous, session);
  for (const std::string& format : options.formats) {
    const std::vector<std::string>& listed = m.files[format];
    std::vector<std::string>& planned = m.writing[format];
    for (const dataset::Episode* episode : episodes) {
      const std::string entry = EntryOf(session, format, *episode);
      if (std::find(listed.begin(), listed.end(), entry) != listed.end()) continue;
      planned.push_back(entry);
      // What it will hold, as for written entries: a killed export's
      // finished entries, adopted by the next, had come without it, and a
      // rate mixed beside them went unwarned.
      NoteEntry(m, format, entry, *episode, options.rate_hz);
    }
    std::sort(planned.begin(), planned.end());
  }
  std::erase_if(m.files, [](const auto& format_entries) { return format_entries.second.empty(); });
  std::erase_if(m.writing, [](const auto& format_entries) { return format_entries.second.empty(); });
  return m;
}

// The manifest after this export. With `remove_stale`, what the earlier
// export of the same session wrote in a format this one rewrote whole, and
// no longer has, is removed (entries are "<format>/<name>", checked on read);
// an entry whose removal fails stays listed.
// Each format's paths are in the order of `episodes`, as every exporter returns them.
ExportManifest Reconcile(const std::optional<ExportManifest>& previous, const dataset::Session& session,
                         const std::vector<const dataset::Episode*>& episodes, const fs::path& out_dir,
                         const WrittenByFormat& written, double rate_hz, bool remove_stale) {
  ExportManifest next = ManifestOf(previous, session);
  for (const auto& [format, paths] : written) {
    std::vector<std::string> now;
    for (size_t i = 0; i < paths.size(); ++i) {
      now.push_back(RelativeTo(out_dir, paths[i]));
      if (i >= episodes.size()) continue;
      NoteEntry(next, format, now.back(), *episodes[i], rate_hz);
    }
    for (const std::string& old : next.files[format]) {
      if (std::find(now.begin(), now.end(), old) != now.end()) continue;
      // An HDF5 file that held an episode written now under another number
      // (places moved by a split or merge) would be a second copy of it.
      const std::string old_id = HeldEpisode(&next, out_dir, old);
      const bool duplicate =
          std::any_of(episodes.begin(), episodes.end(), [&](const dataset::Episode* e) { return e->id == old_id; });
      bool removed = false;
      if ((remove_stale || duplicate) && OursToReplace(out_dir, old)) {
        std::error_code ec;
        fs::remove_all(out_dir / old, ec);
        removed = !ec;
      }
      if (removed) next.episode_of.erase(old);
      else now.push_back(old);  // kept, so still listed
    }
    std::sort(now.begin(), now.end());
    next.files[format] = now;
  }
  // Every entry says what it holds (gaps left by a manifest from before the
  // map are filled), and the map names nothing the folder no longer lists.
  std::map<std::string, std::string> held;
  for (const auto& [format, entries] : next.files)
    for (const std::string& entry : entries)
      if (std::string id = HeldEpisode(&next, out_dir, entry); !id.empty()) held[entry] = id;
  next.episode_of = std::move(held);
  for (auto it = next.frames_of.begin(); it != next.frames_of.end();)
    it = next.episode_of.count(it->first) ? std::next(it) : next.frames_of.erase(it);
  for (auto it = next.rate_of.begin(); it != next.rate_of.end();)
    it = next.episode_of.count(it->first) ? std::next(it) : next.rate_of.erase(it);
  return next;
}

}  // namespace

void RefuseAnotherSessionsFolder(const dataset::Session& session, const fs::path& out_dir,
                                 const std::optional<ExportManifest>& manifest) {
  if (!manifest ||
      SameSession(*manifest, session.id, session.source.path, static_cast<int64_t>(session.frames.size())))
    return;
  const bool same_video = manifest->session_video == session.source.path;
  throw Error("export", out_dir.string(),
              "holds the episodes of another session (" +
                  (same_video ? "of the same video, processed separately" : "of " + manifest->session_video) +
                  "), which this export would overwrite or mix with its own (every session names its "
                  "episode files alike: episode_0.hdf5, ep000/); export each session into a folder of its "
                  "own, or delete this folder if that session's episodes are no longer wanted");
}

std::vector<fs::path> ExportSession(const dataset::Session& session, const fs::path& out_dir,
                                    const ExportOptions& options, const Progress& progress) {
  options.Check();
  // What can fail without writing anything is checked before any folder is made.
  const bool needs_video = options.formats.count("hdf5") || options.formats.count("folder");
  const fs::path video =
      needs_video ? LocateSourceVideo(session, options.video_override, options.same_recording) : fs::path();
  const std::vector<const dataset::Episode*> episodes = dataset::SelectEpisodes(session, options.episode_ids, "export");
  const std::optional<ExportManifest> previous = ReadExportManifest(out_dir);
  RefuseAnotherSessionsFolder(session, out_dir, previous);
  // After the other-session check: --overwrite, which this one suggests, cannot help there.
  RefuseEarlierExports(session, episodes, out_dir, previous, options);
  RefuseReplacingOthersFiles(session, episodes, previous, out_dir, options);
  RefuseReplacingAnotherEpisode(session, episodes, previous, out_dir, options);
  for (const std::string& format : options.formats)
    if (std::error_code ec; fs::exists(out_dir / format, ec) && !fs::is_directory(out_dir / format, ec))
      throw Error("export", (out_dir / format).string(), "exists and is not a folder; nothing was written");
  // Nor a format's folder this user cannot write: found only when that format
  // began, it had failed an export whose earlier formats were replaced already.
  for (const std::string& format : options.formats)
    if (std::error_code ec; fs::is_directory(out_dir / format, ec) && ::access((out_dir / format).c_str(), W_OK) != 0)
      throw Error("export", (out_dir / format).string(), "is not writable; nothing was written");
  if (options.formats.count("folder") || options.formats.count("tum"))
    for (const dataset::Episode* e : episodes)  // they name a folder or file
      if (e->id.empty() || e->id.find('/') != std::string::npos || e->id == "." || e->id == "..")
        throw Error("export", e->id, "episode id cannot be used as a file or folder name; nothing was written");
  // A failed export leaves the episodes it finished (each file is complete)
  // but no empty folder it made itself.
  std::vector<fs::path> made;
  for (const fs::path& folder : {out_dir / "hdf5", out_dir / "folder", out_dir / "tum", out_dir})
    if (!fs::exists(folder)) made.push_back(folder);
  // Episodes say which file their frames came from: with --video, that one
  // (the manifest keeps the session's own name for it, which tells sessions apart).
  // A copy of the same recording (--same-recording) is named by its own fingerprint.
  std::optional<dataset::Session> relocated;
  if (!video.empty() && (!options.video_override.empty() || !OtherVideoThanProcessed(session, video).empty())) {
    relocated = session;
    relocated->source.path = fs::absolute(video).lexically_normal().string();
    if (!relocated->source.fingerprint.empty()) relocated->source.fingerprint = video::FileFingerprint(video);
  }
  WrittenByFormat written;
  try {
    EnsureWritableDirectory(out_dir, "export");
    WriteExportManifest(out_dir, WithPlannedEntries(previous, session, episodes, options));
    // Once a format is in place the manifest says so, with its rate, frames
    // and episodes, and plans the rest: files it replaced had kept their old
    // rate in the manifest after a kill.
    auto format_done = [&] {
      ExportOptions rest = options;
      rest.formats.clear();
      for (const std::string& format : options.formats)
        if (!written.count(format)) rest.formats.insert(format);
      WriteExportManifest(out_dir, WithPlannedEntries(Reconcile(previous, session, episodes, out_dir, written,
                                                                options.rate_hz, false),
                                                      session, episodes, rest));
    };
    ExportInto(relocated ? *relocated : session, out_dir, video, options, progress, written, format_done);
  } catch (...) {
    // The formats that finished are listed (the folder keeps its session's
    // name); nothing is removed after a failure. Nothing written: the
    // manifest is as it was.
    try {
      if (!written.empty()) WriteExportManifest(out_dir, Reconcile(previous, session, episodes, out_dir, written, options.rate_hz, false));
      else if (previous) WriteExportManifest(out_dir, *previous);
      else fs::remove(out_dir / kExportManifestName);
    } catch (const std::exception&) {  // the export's own error is the one to report
    }
    std::error_code ec;
    for (const fs::path& folder : made)
      if (fs::is_directory(folder, ec) && fs::is_empty(folder, ec)) fs::remove(folder, ec);
    if (written.empty()) throw;
    std::string finished;
    for (const auto& [format, paths] : written) finished += (finished.empty() ? "" : ", ") + format;
    // Each format is complete or absent: say which are there, so a rerun knows
    // (a cancelled --overwrite leaves them beside the earlier export's others).
    const std::string stays = finished + " had been written and stays, listed in " +
                              (out_dir / kExportManifestName).string() + "; rerun with --overwrite";
    try {
      throw;
    } catch (const Cancelled&) {
      throw Cancelled(stays);
    } catch (const Error& e) {
      throw Error(std::string(e.what()) + " (" + stays + ")");
    }
  }
  WriteExportManifest(out_dir, Reconcile(previous, session, episodes, out_dir, written, options.rate_hz, options.episode_ids.empty()));
  // Every path as out_dir was given (relative paths stay relative), whatever
  // form each exporter returned it in.
  std::vector<fs::path> all;
  for (const char* format : {"hdf5", "folder", "tum"})
    if (auto it = written.find(format); it != written.end())
      for (const fs::path& p : it->second) all.push_back(out_dir / RelativeTo(out_dir, p));
  return all;
}

}  // namespace egonav::pipeline
