// A session: one source video processed by egonav, with everything a person
// curates on top of it. It is the file the CLI writes (`egonav process`) and
// the GUI opens and saves: versioned JSON, validated on load, written atomically.
//
// Labels are two layers: the automatic labels (motion pipeline output, kept in
// `frames[k].signals`) and the manual corrections, spans painted by a person.
// The final label of a frame is the last correction covering it, else the
// automatic one. Recomputing the automatic layer never touches corrections.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/features/features.h"
#include "core/geometry/camera.h"
#include "core/motion/motion_pipeline.h"
#include "core/vo/visual_odometry.h"

namespace egonav::dataset {

inline constexpr int kSessionSchemaVersion = 1;

enum class LabelSource { kAutomatic, kManual };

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
};

struct FrameRecord {
  int64_t index = 0;
  double t_s = 0;
  vo::FrameDiagnostics vo;
  geometry::RelativeMotion motion;
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  motion::FrameSignals signals;  // automatic layer
};

struct Session {
  int schema_version = kSessionSchemaVersion;
  std::string egonav_version;
  SourceVideo source;
  geometry::CameraIntrinsics camera;  // at VO resolution
  features::ExtractorOptions extractor;
  features::MatcherOptions matcher;
  vo::VoOptions vo;
  motion::MotionOptions motion;
  motion::Mounting mounting;
  std::vector<FrameRecord> frames;
  std::vector<LabelCorrection> corrections;  // later entries win
  std::vector<Episode> episodes;
  std::vector<std::string> warnings;

  motion::Action FinalAction(int64_t frame_index) const;
  LabelSource SourceOf(int64_t frame_index) const;
  // Final labels for all frames, in one pass.
  std::vector<motion::Action> FinalActions() const;
};

nlohmann::json SessionToJson(const Session& session);
// Throws Error naming `where` and the bad field; rejects newer schema versions.
Session SessionFromJson(const nlohmann::json& j, const std::string& where);
void SaveSession(const Session& session, const std::filesystem::path& path);  // atomic
Session LoadSession(const std::filesystem::path& path);

// Re-runs the motion pipeline on the stored relative motions with
// `session.motion`, replacing the automatic layer; corrections are untouched.
void RecomputeAutomaticLabels(Session& session);

}  // namespace egonav::dataset
