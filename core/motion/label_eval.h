// Scores automatic labels against ground truth (the simulator's actions.csv,
// or hand-made labels). Both vectors are per frame, aligned by frame index.
//
//   LabelEvaluation e = EvaluateLabels(predicted, ground_truth);
//   e.accuracy;             // share of frames with the same action, 0..1
//   WriteJsonFile("eval.json", ToJson(e));
//
// Definitions:
// - confusion[g][p]: frames whose ground truth has Action index g and whose
//   prediction has index p (Action::Index(), rows = ground truth).
// - Segments are maximal runs of one action. A predicted segment matches a
//   ground-truth segment of the same action when their IoU (in frames) is
//   >= segment_iou, one to one: each ground-truth segment takes the unmatched
//   predicted one of highest IoU (for IoU >= 0.5 there is at most one, since
//   two disjoint runs cannot both cover half of one interval; below it one
//   long prediction would otherwise match several); precision = matched / predicted segments, recall =
//   matched / ground-truth segments, F1 = 2 matched / (predicted + gt); 0 when
//   there are no segments on either side.
// - Turn onsets: each frame k > 0 where the ground-truth angular part changes
//   to left or right. Its latency is j - k for the first frame j in
//   [k - onset_before_frames, k + onset_after_frames] whose prediction turns
//   the same way (negative = early); none there = a missed onset.
// - Sign flips: frames where the ground truth is forward and the prediction
//   backward, or the reverse.
// - Transitions: per kind, where the prediction puts each ground-truth change
//   (core/motion/transition_timing.h), within transition_window_frames.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/motion/action.h"
#include "core/motion/transition_timing.h"

namespace egonav::motion {

struct LabelEvalOptions {
  double segment_iou = 0.5;       // minimum IoU for a segment match, in (0, 1]
  int onset_before_frames = 30;   // onset search window start, frames before the GT onset
  int onset_after_frames = 60;    // onset search window end, frames after the GT onset
  int transition_window_frames = 30;  // transition timing: search +- this many frames
  void Check() const;
};

struct LabelEvaluation {
  int64_t frames = 0;
  double accuracy = 0;  // 0..1
  std::array<std::array<int64_t, kNumActions>, kNumActions> confusion{};  // [gt][pred]

  int64_t gt_segments = 0, predicted_segments = 0, matched_segments = 0;
  double segment_precision = 0, segment_recall = 0, segment_f1 = 0;

  int64_t turn_onsets = 0;              // ground-truth transitions into a turn
  int64_t missed_turn_onsets = 0;       // no matching predicted turn in the window
  std::vector<int64_t> onset_latencies_frames;  // one per detected onset, in onset order
  std::optional<double> onset_latency_mean_frames, onset_latency_median_frames;
  std::optional<int64_t> onset_latency_max_frames;

  int64_t sign_flips = 0;  // forward <-> backward frames
  std::vector<TransitionTiming> transitions;  // kinds that occur in the ground truth
};

// Throws Error when the sizes differ or the input is empty.
LabelEvaluation EvaluateLabels(const std::vector<Action>& predicted,
                               const std::vector<Action>& ground_truth,
                               const LabelEvalOptions& options = {});

// Keys: accuracy, confusion (9 rows of 9, rows = ground truth, order of
// Action::Index()), segment_f1, turn_onset_latency_frames (median, null when no
// onset was detected), detail {frames, action_names, segments {...},
// turn_onsets {...}, sign_flips, transitions {kind: {...}}}.
nlohmann::json ToJson(const LabelEvaluation& e);

}  // namespace egonav::motion
