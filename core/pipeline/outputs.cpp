#include "core/pipeline/outputs.h"

#include <cstdio>
#include <functional>
#include <optional>

#include "core/geometry/tum.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/json_io.h"

namespace egonav::pipeline {
namespace fs = std::filesystem;

bool IsCompleteOutput(const fs::path& dir) { return fs::is_regular_file(dir / kSessionFileName); }

void WriteDiagnosticsCsv(const dataset::Session& session, const fs::path& path) {
  std::string text =
      "frame,t_s,status,keypoints,matches,inliers,inlier_ratio,parallax_px,keyframe,"
      "v_raw,w_raw_rad_s,v_clipped,w_clipped_rad_s,v_median,w_median_rad_s,v_filtered,"
      "w_filtered_rad_s,signal_valid,discrete,automatic,final,label_source,measured\n";
  std::vector<motion::Action> final_actions = session.FinalActions();
  char buf[512];
  for (size_t k = 0; k < session.frames.size(); ++k) {
    const dataset::FrameRecord& f = session.frames[k];
    const motion::FrameSignals& s = f.signals;
    std::snprintf(buf, sizeof(buf),
                  "%lld,%.6f,%s,%d,%d,%d,%.4f,%.3f,%lld,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,",
                  static_cast<long long>(f.index), f.t_s, vo::ToString(f.vo.status), f.vo.keypoints,
                  f.vo.matches, f.vo.inliers, f.vo.inlier_ratio, f.vo.parallax_px,
                  static_cast<long long>(f.vo.keyframe), s.v_raw, s.w_raw, s.v_clipped, s.w_clipped,
                  s.v_median, s.w_median, s.v_filtered, s.w_filtered, s.valid ? 1 : 0);
    text += buf;
    text += motion::ToString(s.discrete) + "," + motion::ToString(s.action) + "," +
            motion::ToString(final_actions[k]) + "," +
            (session.SourceOf(f.index) == dataset::LabelSource::kManual ? "manual" : "automatic") + "," +
            (f.vo.measured ? "1" : "0") + "\n";
  }
  WriteFileAtomic(path, text);
}

namespace {

// Whether the replaced session's feature log is the file `session` has just
// written (the folder's session.vo_features.bin): the earlier one is gone.
bool FeatureLogWasReplaced(const nlohmann::json& replaced_head, const fs::path& replaced_file,
                           const dataset::Session& session) {
  const auto field = replaced_head.find("vo_feature_log");
  if (field == replaced_head.end() || !field->is_string() || session.vo_feature_log.empty()) return false;
  const std::string earlier = field->get<std::string>();
  if (earlier.empty()) return false;
  const fs::path earlier_log = fs::path(earlier).is_relative() ? replaced_file.parent_path() / earlier : fs::path(earlier);
  std::error_code ec;  // the new log exists; equivalent() also sees through symlinked folders
  return fs::equivalent(earlier_log, session.vo_feature_log, ec) ||
         fs::absolute(earlier_log).lexically_normal() == fs::absolute(session.vo_feature_log).lexically_normal();
}

// A copy, not a move: until the new session is written the folder stays
// complete. A copy whose feature log this run replaced names none: the studio
// would draw the new run's keypoints and matches over the earlier labels. The
// field is removed from the file's JSON as it is (every other value kept as
// written, whatever schema version wrote it).
void KeepReplacedSession(const fs::path& earlier, const fs::path& kept, bool drop_feature_log) {
  if (drop_feature_log) {
    nlohmann::json doc = ReadJsonFile(earlier, "session");
    doc.erase("vo_feature_log");
    std::string text;
    try {
      text = dataset::SessionDocumentText(doc);
    } catch (const nlohmann::json::exception&) {
      text = doc.dump(1) + "\n";  // a frame table of another shape: plain JSON
    }
    WriteFileAtomic(kept, text);
    return;
  }
  // Whole or not at all, as every other file here: a copy cut short by a full
  // disk had left half a session under the backup's name.
  WriteFileAtomic(kept, ReadFileBytes(earlier, "session"));
}

// What a person made in a saved session that processing does not make:
// corrections, or episodes other than the ones processing made now (the same
// video and options give the same). "" when nothing.
std::string EditsIn(const nlohmann::json& head, const dataset::Session& processed) {
  const auto corrections_field = head.find("corrections");
  const size_t corrections =
      corrections_field != head.end() && corrections_field->is_array() ? corrections_field->size() : 0;
  const bool episodes_edited =
      head.contains("episodes") && head["episodes"] != dataset::EpisodesToJson(processed.episodes);
  std::string edits = corrections > 0 ? std::to_string(corrections) + " label correction" +
                                            (corrections > 1 ? "s" : "")
                                      : "";
  if (episodes_edited) edits += std::string(edits.empty() ? "" : " and ") + "edited episodes";
  return edits;
}

// `kept` with a number: session.previous.2.json, the first that is free.
fs::path NumberedBackup(const fs::path& kept) {
  const std::string stem = kept.stem().string();  // "session.previous"
  for (int n = 2;; ++n) {
    const fs::path candidate = kept.parent_path() / (stem + "." + std::to_string(n) + kept.extension().string());
    if (!fs::exists(candidate)) return candidate;
  }
}

}  // namespace

fs::path PreviousSessionPath(const fs::path& session_file) {
  fs::path kept = session_file;
  return kept.replace_extension(".previous.json");  // session.json -> session.previous.json
}

void PrepareToReplaceSessionFile(dataset::Session& session, const fs::path& earlier) {
  const std::optional<nlohmann::json> head = dataset::ReadSessionHead(earlier);
  if (!head) return;
  dataset::AdoptIdOfReplacedSession(session, *head);
  const fs::path kept = PreviousSessionPath(earlier);
  const std::string edits = EditsIn(*head, session);
  // An earlier backup that holds a person's edits is never replaced: kept as
  // it is when the session replaced now has none (a second --overwrite), else
  // moved aside to a numbered name.
  const std::optional<nlohmann::json> kept_head = dataset::ReadSessionHead(kept);
  const std::string kept_edits = kept_head ? EditsIn(*kept_head, session) : "";
  if (edits.empty() && !kept_edits.empty()) return;
  std::string moved_aside;
  if (!kept_edits.empty()) {
    const fs::path aside = NumberedBackup(kept);
    std::error_code ec;
    fs::rename(kept, aside, ec);
    if (ec) throw Error("output", kept.string(), "cannot move the earlier kept session aside: " + ec.message());
    moved_aside = "; the one kept before, with " + kept_edits + ", is now " + aside.string();
  }
  KeepReplacedSession(earlier, kept, FeatureLogWasReplaced(*head, earlier, session));
  if (edits.empty()) return;
  session.warnings.push_back("output: the session this replaced had " + edits + "; it is kept as " + kept.string() +
                             moved_aside);
}

void PrepareToReplace(dataset::Session& session, const fs::path& dir) {
  PrepareToReplaceSessionFile(session, dir / kSessionFileName);
}

void PrepareOutputFolder(const fs::path& dir) {
  EnsureWritableDirectory(dir, "output");
  RemoveTempFilesOfDeadWriters(dir);
}

void WriteProcessOutputs(const dataset::Session& session, const fs::path& dir, bool overwrite) {
  if (IsCompleteOutput(dir) && !overwrite)
    throw Error("output", dir.string(),
                "already holds a processed session (use --overwrite to replace it)");
  EnsureWritableDirectory(dir, "output");
  // All three are written beside their targets first and put in place only
  // once every one is complete: a disk filling up on the session had left
  // this run's diagnostics beside the earlier run's session, a folder that
  // still read as finished.
  AtomicFile diagnostics(dir / "diagnostics.csv"), trajectory(dir / "trajectory.tum"),
      session_file(dir / kSessionFileName);
  // A failure is said of the file it is for, not of its temporary name.
  auto stage = [](AtomicFile& file, const std::function<void(const fs::path&)>& write) {
    try {
      write(file.temp_path());
    } catch (const Error& e) {
      throw Error("output", file.target().string(), e.problem());
    }
  };
  stage(diagnostics, [&](const fs::path& temp) { WriteDiagnosticsCsv(session, temp); });
  std::vector<geometry::TimedPose> poses;
  poses.reserve(session.frames.size());
  for (const auto& f : session.frames) poses.push_back({f.t_s, f.world_from_cam});
  stage(trajectory, [&](const fs::path& temp) {
    geometry::WriteTum(temp, poses,
                       "egonav VO trajectory of " + session.source.path +
                           "\nT_world_cam, camera optical frame; monocular: no metric scale");
  });
  stage(session_file, [&](const fs::path& temp) { dataset::SaveSession(session, temp); });
  diagnostics.Commit();
  trajectory.Commit();
  session_file.Commit();  // last: marks the folder complete
}

}  // namespace egonav::pipeline
