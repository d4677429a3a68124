// `egonav eval labels`: an episode's labels against the simulator's ground truth.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/dataset/session.h"
#include "core/motion/label_eval.h"
#include "core/motion/motion_options.h"
#include "core/motion/motion_pipeline.h"

namespace egonav::pipeline {

struct LabelEvalRequest {
  std::filesystem::path labels;        // process output folder, session JSON, or folder export episode
  std::filesystem::path ground_truth;  // `sim walk` folder (actions.csv) or an actions CSV
  // Relabel the session with this preset before scoring (corrections still win);
  // empty = score the labels as saved.
  std::string preset;
  motion::LabelEvalOptions options;
};

// The session's camera mounting against the one the ground-truth poses hold
// (a sim walk's groundtruth.tum beside its actions.csv, over the frames
// scored): how far the robot frame, and the studio's horizon, sit off the truth.
struct MountingCheck {
  motion::Mounting session;       // as saved, or as the preset's relabelling estimated it
  motion::Mounting ground_truth;  // motion::MeanMountingOfPoses
  double error_deg = 0;           // angle between their up directions
  dataset::MountingSource source = dataset::MountingSource::kEstimated;  // of the session's
};

struct LabelEvalResult {
  motion::LabelEvaluation evaluation;
  std::optional<MountingCheck> mounting;  // when the ground truth has poses
  std::string preset;      // preset whose labels were scored (its name)
  std::string preset_file;  // the file LabelEvalRequest::preset named, if it named one (not a bundled name)
  int64_t frames_compared = 0;
  // What makes the score doubtful: the motion warnings of the preset that made
  // the labels (as `process` prints them), frames on one side only, a ground
  // truth of another video than the session's.
  std::vector<std::string> warnings;
  nlohmann::json ToJson() const;
  std::string ToText() const;
};

// Frames are aligned by source frame index; frames present on one side only are
// not scored (counted in the JSON, and a warning). Throws Error for unreadable inputs or no overlap.
LabelEvalResult EvaluateLabelsAgainstGroundTruth(const LabelEvalRequest& request);

}  // namespace egonav::pipeline
