// Where predicted labels put each ground-truth transition, by kind: the
// systematic biases a preset has (stops called late, veers ended early) that
// the per-frame accuracy only shows as a total.
//
//   std::vector<TransitionTiming> t = TimeTransitions(predicted, ground_truth);
//   t[i].kind;            // "forward_to_stop", "turn_end_walking", ...
//   t[i].median_frames;   // + = the prediction changes later than the truth
//
// Kinds: the linear part changing ("<from>_to_<to>": stop_to_forward,
// forward_to_stop, stop_to_backward, backward_to_stop, forward_to_backward,
// backward_to_forward) and the angular part starting or ending a turn
// ("turn_start_walking", "turn_end_walking", "turn_start_in_place",
// "turn_end_in_place"; walking = the ground truth's linear part at that frame
// is forward or backward; a direct left <-> right switch counts as a start).
// A ground-truth transition at frame k is found when the predicted part makes
// the same change (same values before and after) at a frame j within
// [k - window_frames, k + window_frames]; the nearest such j gives offset j - k.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/motion/action.h"

namespace egonav::motion {

struct TransitionTiming {
  std::string kind;
  int64_t count = 0;                   // ground-truth transitions of this kind
  std::vector<int64_t> offsets_frames; // one per found transition, in frame order
  std::optional<double> median_frames, mean_frames;
  int64_t Missed() const { return count - static_cast<int64_t>(offsets_frames.size()); }
};

// Median and mean of frame offsets (latencies), both empty for no offsets.
struct OffsetSummary {
  std::optional<double> median_frames, mean_frames;
};
OffsetSummary SummariseOffsets(const std::vector<int64_t>& offsets_frames);

// One entry per kind that occurs in the ground truth, in the order of the
// header comment. Throws Error when the sizes differ or window_frames < 0.
std::vector<TransitionTiming> TimeTransitions(const std::vector<Action>& predicted,
                                              const std::vector<Action>& ground_truth, int window_frames = 30);

// {kind: {count, found, missed, offsets_frames, median_frames, mean_frames}}.
nlohmann::json ToJson(const std::vector<TransitionTiming>& timings);

}  // namespace egonav::motion
