// A session: one source video processed by egonav, with everything a person
// curates on top of it. It is the file the CLI writes (`egonav process`) and
// the GUI opens and saves: versioned JSON, validated on load, written atomically.
//
// Labels are two layers: the automatic labels (motion pipeline output, kept in
// `frames[k].signals`) and the manual corrections, spans painted by a person.
// The final label of a frame is the last correction covering it, else the
// automatic one. Recomputing the automatic layer never touches corrections.
//
//   Session s = LoadSession("out/session.json");          // throws Error naming file + field
//   s.corrections.push_back({{120, 180}, {motion::Linear::kStop, motion::Angular::kStraight}});
//   std::vector<motion::Action> labels = s.FinalActions();  // one pass, O(frames + corrections)
//   SaveSession(s, "out/session.json");                    // temp file + rename
//
// File layout (schema_version 1): one JSON object; options, source, episodes
// and corrections as nested objects; the per-frame records as a table
//   "frames": {"columns": ["index", "t_s", ...], "rows": [[0, 0.0, ...], ...]}
// written one row per line, so a 10-minute 60 fps session stays a few MB of
// greppable text and loads in a fraction of a second. Rotations are stored as
// quaternions [qx, qy, qz, qw] (Hamilton, as in TUM files), actions by name
// ("forward_left"), VO status by name ("low_parallax"). Readers find columns
// by name; a missing or unknown column is an error naming it, a bad cell names
// the frame row and column ("field 'frames[12].t_s' has the wrong type").
// Files with a schema_version newer than kSessionSchemaVersion are rejected.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/features/features.h"
#include "core/geometry/camera.h"
#include "core/motion/motion_pipeline.h"
#include "core/util/error.h"
#include "core/video/content_signature.h"
#include "core/vo/visual_odometry.h"

namespace egonav::dataset {

// 2: the optional top-level "vo_feature_log" (older builds reject it as an
// unknown field, so they get the clear "newer schema" message instead).
// 3: the optional top-level "session_id".
// 4: the optional "source.fingerprint".
// 5: the optional "source.content_signature".
// Older files are read as they are.
inline constexpr int kSessionSchemaVersion = 5;

enum class LabelSource { kAutomatic, kManual };
const char* ToString(LabelSource source);  // "automatic" | "manual"


// Frame ranges are half-open [begin, end) in source-video frame indices.
struct FrameRange {
  int64_t begin = 0;
  int64_t end = 0;
  int64_t size() const { return end - begin; }
  bool Contains(int64_t frame) const { return frame >= begin && frame < end; }
  friend bool operator==(const FrameRange&, const FrameRange&) = default;
};

struct LabelCorrection {
  FrameRange range;
  motion::Action action;
  friend bool operator==(const LabelCorrection&, const LabelCorrection&) = default;
};

// A language prompt for part of an episode ("Move to find a red apple in the room.").
struct PromptSpan {
  FrameRange range;
  std::string text;
  friend bool operator==(const PromptSpan&, const PromptSpan&) = default;
};

struct Episode {
  std::string id;    // unique within the session, e.g. "ep000"
  FrameRange range;  // trimmed span of the source video
  std::string instruction;          // episode-level prompt
  std::vector<PromptSpan> prompts;  // optional finer prompts within the range
  // Free tags; conventional keys: source (human|robot), fruit, goal, start, condition (NoD|Dist).
  std::map<std::string, std::string> tags;
  friend bool operator==(const Episode&, const Episode&) = default;
};

struct SourceVideo {
  std::string path;        // as given by the user (absolute when written by the CLI)
  int width = 0;           // decoded size after rotation, pixels
  int height = 0;
  double fps = 0;          // nominal frame rate from the container
  int64_t frame_count = 0; // frames actually decoded
  int rotation_deg = 0;    // clockwise rotation applied from the container's tag
  // video::FileFingerprint of the video file processed ("" = not recorded:
  // an image folder, or a session from before schema 4). A file at `path`
  // with another fingerprint is another video, whatever its name and length.
  std::string fingerprint;
  // Thumbnails of frames spread over the video as processing decoded them
  // (empty: a session from before schema 5): what tells a remux or
  // re-encode of this recording from another recording (pipeline::RecordingDifferences).
  video::ContentSignature content;
};

struct FrameRecord {
  int64_t index = 0;  // source-video frame index; strictly increasing over Session::frames
  double t_s = 0;     // presentation timestamp, seconds
  vo::FrameDiagnostics vo;
  geometry::RelativeMotion motion;
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  motion::FrameSignals signals;  // automatic layer
};

struct Session {
  int schema_version = kSessionSchemaVersion;
  std::string egonav_version;  // of the build that processed the video
  // Made once, when the video is processed (NewSessionId), and kept by every
  // save: two sessions of one video (processed with two presets, say) are
  // told apart by it, e.g. by an export folder. Empty in files from before
  // schema 3.
  std::string id;
  SourceVideo source;
  geometry::CameraIntrinsics camera;  // at VO resolution
  features::ExtractorOptions extractor;
  features::MatcherOptions matcher;
  vo::VoOptions vo;
  motion::MotionOptions motion;
  motion::Mounting mounting;
  // How far the camera looked off its direction of travel while walking
  // (motion::MotionResult::gaze_off_path_median_deg): a phone held ahead a few
  // degrees, a head-worn camera 12-27. NaN when unknown (too little walking,
  // or a session written before it was measured); JSON null.
  double gaze_off_path_median_deg = std::numeric_limits<double>::quiet_NaN();
  std::vector<FrameRecord> frames;
  std::vector<LabelCorrection> corrections;  // later entries win
  std::vector<Episode> episodes;
  // The VO feature log written while processing (core/vo/feature_log.h), or
  // empty. Absolute in memory; SaveSession writes it relative to the session
  // file when it lies in the same folder, LoadSession resolves it back, so a
  // session folder can be moved or copied whole.
  std::string vo_feature_log;
  // Human-readable notes from processing. Those of the motion stage start with
  // kMotionWarningPrefix, so RecomputeAutomaticLabels can replace them.
  std::vector<std::string> warnings;

  // Label of the frame with source index `frame_index`; throws Error when the
  // session has no such frame.
  motion::Action FinalAction(int64_t frame_index) const;
  LabelSource SourceOf(int64_t frame_index) const;
  // Final labels / their sources for all frames (aligned with `frames`), in one
  // pass: corrections are painted last-first onto not-yet-painted frames with a
  // skip list, O(frames + corrections) up to an inverse-Ackermann factor.
  std::vector<motion::Action> FinalActions() const;
  std::vector<LabelSource> FinalSources() const;
  // Position in `frames` of source frame `frame_index`, nullopt if absent. O(1)
  // when indices are contiguous (the usual case), else a binary search.
  std::optional<size_t> FramePosition(int64_t frame_index) const;
  // The source frames the session covers: [frames.front().index, frames.back().index + 1).
  FrameRange FrameSpan() const;
};

inline constexpr const char* kMotionWarningPrefix = "motion: ";

nlohmann::json SessionToJson(const Session& session);
// Throws Error naming `where` and the bad field; rejects newer schema versions.
Session SessionFromJson(const nlohmann::json& j, const std::string& where);
void SaveSession(const Session& session, const std::filesystem::path& path);  // atomic
// The text SaveSession writes at `path` (a feature log beside it is named relative to it).
std::string SessionFileText(const Session& session, const std::filesystem::path& path);
// The text SaveSession writes for a session document (SessionToJson's shape:
// fields pretty-printed, one line per frame row). Throws nlohmann::json's
// exceptions for a "frames" without columns and rows.
std::string SessionDocumentText(const nlohmann::json& doc);
Session LoadSession(const std::filesystem::path& path);  // SessionFromJson + ResolveSessionPaths

// 16 random hex digits for Session::id.
std::string NewSessionId();
// The session file's JSON without its frame table (read past it), or nullopt
// when the file is absent or not JSON.
std::optional<nlohmann::json> ReadSessionHead(const std::filesystem::path& session_file);
// A session of the same video written over the one saved at `session_file`
// (process --overwrite, a batch redo, the studio processing or saving onto
// it) replaces it: it takes that session's id, so that the exports made of it
// stay its own. Nothing changes when the file is absent, unreadable, from
// before ids, or of another video (the same file, or one of the same name and
// frame count after a move).
void AdoptIdOfReplacedSession(Session& session, const std::filesystem::path& session_file);
// The same, from the replaced session's head (ReadSessionHead).
void AdoptIdOfReplacedSession(Session& session, const nlohmann::json& replaced_head);
// The "episodes" array of SessionToJson.
nlohmann::json EpisodesToJson(const std::vector<Episode>& episodes);

// Makes the paths a session file holds relative to itself absolute (the VO
// feature log); every reader of session files calls it.
void ResolveSessionPaths(Session& session, const std::filesystem::path& session_file);

// Re-runs the motion pipeline on the stored relative motions with
// `session.motion`, replacing the automatic layer (frames[k].signals), the
// mounting, the gaze-off-path figure and the motion warnings; corrections and
// episodes are untouched. The frame rate is source.fps, else the median frame
// interval.
void RecomputeAutomaticLabels(Session& session);

// Where the session's camera mounting comes from, for people: "estimated",
// "from the preset", or "level assumed" (the preset asked for an estimate
// and the trajectory gave none).
enum class MountingSource { kEstimated, kPreset, kLevelAssumed };
MountingSource MountingSourceOf(const Session& session);
const char* ToString(MountingSource source);  // "estimated", "preset", "level_assumed" (JSON)
const char* Describe(MountingSource source);  // "estimated from the trajectory", ...
std::optional<MountingSource> MountingSourceFromString(std::string_view name);  // ToString's inverse

// Everything RecomputeAutomaticLabels writes, so that an edit that relabels
// can put the session back as it was.
struct AutomaticLabels {
  motion::Mounting mounting;
  double gaze_off_path_median_deg = std::numeric_limits<double>::quiet_NaN();
  std::vector<motion::FrameSignals> signals;  // per frame
  std::vector<std::string> warnings;
};
AutomaticLabels SaveAutomaticLabels(const Session& session);
// Restores what SaveAutomaticLabels took (signals for as many frames as both have).
void RestoreAutomaticLabels(Session& session, const AutomaticLabels& saved);

// The relative motions stored in the frames, in order (input of the motion stage).
std::vector<geometry::RelativeMotion> RelativeMotions(const Session& session);

}  // namespace egonav::dataset
