#include "core/pipeline/evaluate.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>

#include "core/dataset/actions_csv.h"
#include "core/geometry/tum.h"
#include "core/motion/motion_pipeline.h"
#include "core/pipeline/assets.h"
#include "core/pipeline/export.h"
#include "core/pipeline/outputs.h"
#include "core/util/error.h"

namespace egonav::pipeline {
namespace fs = std::filesystem;

namespace {

constexpr double kRadToDeg = 180 / std::numbers::pi;

struct Labels {
  std::map<int64_t, motion::Action> by_frame;
  std::string preset;
  fs::path source_video;  // the session's
  std::vector<std::string> motion_warnings;  // of the preset that labelled them ("forward can never fire")
  motion::Mounting mounting;
  dataset::MountingSource mounting_source = dataset::MountingSource::kEstimated;
};

Labels ReadPredicted(const fs::path& path, const std::string& preset) {
  Labels labels;
  // A folder export episode: actions.csv sampled at the export rate carries
  // sample numbers, not source frames, so only sessions are scored directly.
  if (fs::is_directory(path) && fs::exists(path / "actions.csv") && !fs::exists(path / "session.json"))
    throw Error("eval", path.string(),
                "is a folder export (resampled); give the process output folder or session.json");
  dataset::Session session = LoadSessionFrom(path);
  if (!preset.empty()) {
    session.motion = LoadPreset(preset);
    dataset::RecomputeAutomaticLabels(session);  // replaces the motion warnings too
  }
  for (const std::string& w : session.warnings)
    if (w.rfind(dataset::kMotionWarningPrefix, 0) == 0) labels.motion_warnings.push_back(w);
  labels.preset = session.motion.name;
  labels.source_video = session.source.path;
  labels.mounting = session.mounting;
  labels.mounting_source = dataset::MountingSourceOf(session);
  std::vector<motion::Action> actions = session.FinalActions();
  for (size_t k = 0; k < session.frames.size(); ++k) labels.by_frame[session.frames[k].index] = actions[k];
  return labels;
}

std::string ShortName(motion::Action a) {
  std::string name;
  name += a.linear == motion::Linear::kForward ? 'F' : a.linear == motion::Linear::kStop ? 'S' : 'B';
  name += a.angular == motion::Angular::kLeft ? 'L' : a.angular == motion::Angular::kStraight ? '-' : 'R';
  return name;
}

std::string FormatFrames(double frames) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", frames);
  return buf;
}

// One line per transition kind: found of count, median and mean offset.
std::string TransitionsText(const std::vector<motion::TransitionTiming>& transitions) {
  if (transitions.empty()) return {};
  std::string text = "  transitions (offset of the predicted change, frames; - = early, + = late):\n";
  char buf[160];
  for (const motion::TransitionTiming& t : transitions) {
    std::snprintf(buf, sizeof(buf), "    %-20s %3lld of %3lld found", t.kind.c_str(),
                  static_cast<long long>(t.offsets_frames.size()), static_cast<long long>(t.count));
    text += buf;
    if (t.median_frames) {
      std::snprintf(buf, sizeof(buf), ", median %+.1f, mean %+.1f", *t.median_frames, *t.mean_frames);
      text += buf;
    }
    text += "\n";
  }
  return text;
}

// A `sim walk` folder holds the video its ground truth is of. When both
// files are there and plainly differ (not the same file, not a copy of the
// same size), the score compares two different walks.
std::optional<std::string> OtherVideo(const fs::path& session_video, const fs::path& ground_truth) {
  const fs::path truth_video = ground_truth / "video.mp4";
  std::error_code ec;
  if (session_video.empty() || !fs::is_regular_file(session_video, ec) || !fs::is_regular_file(truth_video, ec))
    return std::nullopt;
  if (fs::equivalent(session_video, truth_video, ec) ||
      fs::file_size(session_video, ec) == fs::file_size(truth_video, ec))
    return std::nullopt;
  return "the session was made from " + session_video.string() + ", the ground truth is of " +
         truth_video.string() + ": another video?";
}

// A session given as the ground truth (its folder or JSON): a preset, or
// another processing, scored against the labels a person corrected there.
bool IsSession(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return fs::exists(path / kSessionFileName, ec) && !fs::exists(path / "actions.csv", ec);
  return path.extension() == ".json";
}

// Its final labels (automatic where not corrected), one row per frame.
std::vector<dataset::ActionRow> SessionLabelRows(const dataset::Session& session) {
  const std::vector<motion::Action> labels = session.FinalActions();
  std::vector<dataset::ActionRow> rows(labels.size());
  for (size_t k = 0; k < labels.size(); ++k) {
    rows[k].frame = session.frames[k].index;
    rows[k].t_s = session.frames[k].t_s;
    rows[k].action = labels[k];
  }
  return rows;
}

// A sim walk folder's groundtruth.tum (beside its actions.csv) holds a pose
// per video frame, in order: the mounting over the frames scored. nullopt
// without the file; a warning when it does not hold a pose per ground-truth
// row (another walk's, or not the simulator's).
std::optional<MountingCheck> CheckMounting(const Labels& labels, const std::vector<int64_t>& scored_frames,
                                           const fs::path& actions_csv, size_t truth_rows,
                                           std::vector<std::string>& warnings) {
  const fs::path tum = actions_csv.parent_path() / "groundtruth.tum";
  if (std::error_code ec; !fs::is_regular_file(tum, ec)) return std::nullopt;
  const std::vector<geometry::TimedPose> poses = geometry::ReadTum(tum);
  if (poses.size() != truth_rows) {
    warnings.push_back(tum.string() + " holds " + std::to_string(poses.size()) + " poses for the " +
                       std::to_string(truth_rows) + " frames of " + actions_csv.string() +
                       ": the camera mounting is not checked");
    return std::nullopt;
  }
  std::vector<geometry::TimedPose> scored;
  for (int64_t frame : scored_frames)
    if (frame >= 0 && frame < static_cast<int64_t>(poses.size())) scored.push_back(poses[frame]);
  if (scored.empty()) return std::nullopt;
  MountingCheck check{labels.mounting, motion::MeanMountingOfPoses(scored), 0.0, labels.mounting_source};
  check.error_deg = motion::MountingErrorRad(check.session, check.ground_truth) * kRadToDeg;
  return check;
}

}  // namespace

LabelEvalResult EvaluateLabelsAgainstGroundTruth(const LabelEvalRequest& request) {
  const bool truth_is_session = IsSession(request.ground_truth);
  std::optional<dataset::Session> truth_session;
  if (truth_is_session) truth_session = LoadSessionFrom(request.ground_truth);
  fs::path gt_path = truth_is_session ? request.ground_truth
                     : fs::is_directory(request.ground_truth) ? request.ground_truth / "actions.csv"
                                                              : request.ground_truth;
  // A folder export's actions.csv looks like the simulator's, but its frames
  // are sample numbers at the export rate: scored as video frames it had
  // given 20 % for the session's own labels, in silence.
  if (std::error_code ec; fs::exists(gt_path.parent_path() / "episode.json", ec))
    throw Error("eval", gt_path.string(),
                "is a folder export's actions.csv (its frames are sample numbers at the export rate, not the "
                "video's frames); give the simulator's walk folder or an actions.csv numbered by video frame");
  std::vector<dataset::ActionRow> gt_rows =
      truth_session ? SessionLabelRows(*truth_session) : dataset::ReadActionsCsv(gt_path);
  Labels predicted = ReadPredicted(request.labels, request.preset);

  std::vector<motion::Action> pred, gt;
  std::vector<int64_t> scored_frames;
  for (const dataset::ActionRow& row : gt_rows) {
    auto it = predicted.by_frame.find(row.frame);
    if (it == predicted.by_frame.end()) continue;
    pred.push_back(it->second);
    gt.push_back(row.action);
    scored_frames.push_back(row.frame);
  }
  if (gt.empty())
    throw Error("eval", request.labels.string(), "no frame in common with " + gt_path.string());
  LabelEvalResult result;
  result.warnings = predicted.motion_warnings;
  if (NamesPresetFile(request.preset)) result.preset_file = request.preset;
  const int64_t common = static_cast<int64_t>(gt.size());
  const int64_t session_only = static_cast<int64_t>(predicted.by_frame.size()) - common;
  const int64_t truth_only = static_cast<int64_t>(gt_rows.size()) - common;
  if (session_only > 0)
    result.warnings.push_back(std::to_string(session_only) + " of the session's " +
                              std::to_string(predicted.by_frame.size()) + " frames have no ground truth in " +
                              gt_path.string() + " (not scored)");
  if (truth_only > 0)
    result.warnings.push_back(std::to_string(truth_only) + " of the " + std::to_string(gt_rows.size()) +
                              " ground-truth frames are not in the session (not scored)");
  if (std::optional<std::string> other = OtherVideo(predicted.source_video, request.ground_truth))
    result.warnings.push_back(*other);
  if (std::any_of(gt_rows.begin(), gt_rows.end(),
                  [](const dataset::ActionRow& row) { return row.source == dataset::kLabelsFromExactPoses; }))
    result.warnings.push_back(gt_path.string() + " holds a motion preset's labels of the exact poses (sim walk "
                              "--trajectory), not a walker's commands: this scores what VO's errors do to the "
                              "labels, not how right the preset is");
  if (truth_session && !predicted.source_video.empty() && truth_session->source.path != predicted.source_video.string())
    result.warnings.push_back("the session was made from " + predicted.source_video.string() +
                              ", the ground-truth session from " + truth_session->source.path + ": another video?");
  result.evaluation = motion::EvaluateLabels(pred, gt, request.options);
  if (!truth_is_session)
    result.mounting = CheckMounting(predicted, scored_frames, gt_path, gt_rows.size(), result.warnings);
  result.preset = predicted.preset;
  result.frames_compared = static_cast<int64_t>(gt.size());
  return result;
}

nlohmann::json LabelEvalResult::ToJson() const {
  nlohmann::json j = motion::ToJson(evaluation);
  j["preset"] = preset;
  if (!preset_file.empty()) j["preset_file"] = preset_file;
  j["frames_compared"] = frames_compared;
  if (mounting) {
    j["mounting"] = {{"pitch_down_deg", mounting->session.pitch_down_rad * kRadToDeg},
                     {"roll_deg", mounting->session.roll_rad * kRadToDeg},
                     {"estimated", mounting->session.estimated},
                     {"source", dataset::ToString(mounting->source)},
                     {"ground_truth_pitch_down_deg", mounting->ground_truth.pitch_down_rad * kRadToDeg},
                     {"ground_truth_roll_deg", mounting->ground_truth.roll_rad * kRadToDeg},
                     {"error_deg", mounting->error_deg}};
  }
  j["warnings"] = warnings;
  return j;
}

std::string LabelEvalResult::ToText() const {
  const motion::LabelEvaluation& e = evaluation;
  // The file's path may be long: kept out of the fixed-size buffer.
  std::string text = "labels (preset '" + preset + "'" + (preset_file.empty() ? "" : " from " + preset_file) +
                     ") vs ground truth over " + std::to_string(frames_compared) + " frames:\n";
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "  per-frame accuracy   %.1f %%\n"
                "  segment F1           %.3f (%lld predicted, %lld ground-truth segments, %lld matched)\n"
                "  turn onsets          %lld, missed %lld, latency median %s frames, max %s\n"
                "  forward/backward sign flips  %lld frames\n",
                100.0 * e.accuracy, e.segment_f1,
                static_cast<long long>(e.predicted_segments), static_cast<long long>(e.gt_segments),
                static_cast<long long>(e.matched_segments), static_cast<long long>(e.turn_onsets),
                static_cast<long long>(e.missed_turn_onsets),
                e.onset_latency_median_frames ? FormatFrames(*e.onset_latency_median_frames).c_str() : "-",
                e.onset_latency_max_frames ? std::to_string(*e.onset_latency_max_frames).c_str() : "-",
                static_cast<long long>(e.sign_flips));
  text += buf;
  if (mounting) {
    std::snprintf(buf, sizeof(buf),
                  "  camera mounting      pitch %.1f deg down, roll %.1f (%s) against the ground truth's %.1f / %.1f: "
                  "%.1f deg off\n",
                  mounting->session.pitch_down_rad * kRadToDeg, mounting->session.roll_rad * kRadToDeg,
                  dataset::Describe(mounting->source), mounting->ground_truth.pitch_down_rad * kRadToDeg,
                  mounting->ground_truth.roll_rad * kRadToDeg, mounting->error_deg);
    text += buf;
  }
  text += TransitionsText(e.transitions);
  text += "  confusion (rows = ground truth, columns = predicted; F/S/B = forward/stop/backward,\n"
          "  L/-/R = left/straight/right):\n                   ";  // under the names, "backward_straight" the longest
  for (int p = 0; p < motion::kNumActions; ++p) text += "    " + ShortName(motion::Action::FromIndex(p));
  text += "\n";
  for (int g = 0; g < motion::kNumActions; ++g) {
    std::snprintf(buf, sizeof(buf), "  %-17s", motion::ToString(motion::Action::FromIndex(g)).c_str());
    text += buf;
    for (int p = 0; p < motion::kNumActions; ++p) {
      std::snprintf(buf, sizeof(buf), "%6lld", static_cast<long long>(e.confusion[g][p]));
      text += buf;
    }
    text += "\n";
  }
  return text;
}

}  // namespace egonav::pipeline
