#include "core/motion/transition_timing.h"

#include <algorithm>
#include <numeric>

#include "core/util/error.h"

namespace egonav::motion {
namespace {

// A change of one part of the label between frames k - 1 and k.
struct Change {
  int before, after;  // Linear or Angular values as ints
  bool operator==(const Change& o) const { return before == o.before && after == o.after; }
};

int Part(const Action& a, bool angular) {
  return angular ? static_cast<int>(a.angular) : static_cast<int>(a.linear);
}

// The kind of the ground-truth change `c` of one part, made at `at`; empty for none.
std::string KindOf(const Change& c, bool angular, const Action& at) {
  if (c.before == c.after) return {};
  if (!angular)
    return std::string(ToString(static_cast<Linear>(c.before))) + "_to_" + ToString(static_cast<Linear>(c.after));
  const bool walking = at.linear != Linear::kStop;
  const bool starts = static_cast<Angular>(c.after) != Angular::kStraight;
  return std::string(starts ? "turn_start_" : "turn_end_") + (walking ? "walking" : "in_place");
}

const std::vector<std::string>& KindOrder() {
  static const std::vector<std::string> order = {
      "stop_to_forward",     "forward_to_stop",    "stop_to_backward",  "backward_to_stop",
      "forward_to_backward", "backward_to_forward", "turn_start_walking", "turn_end_walking",
      "turn_start_in_place", "turn_end_in_place"};
  return order;
}

// Offset to the nearest predicted frame j in [k - window, k + window] where
// the part makes the same change; none when there is no such frame.
std::optional<int64_t> NearestSameChange(const std::vector<Action>& pred, const Change& c, bool angular, int64_t k,
                                         int64_t window) {
  const int64_t n = static_cast<int64_t>(pred.size());
  for (int64_t d = 0; d <= window; ++d)
    for (int64_t j : {k - d, k + d}) {
      if (j < 1 || j >= n) continue;
      const Change p{Part(pred[static_cast<size_t>(j - 1)], angular), Part(pred[static_cast<size_t>(j)], angular)};
      if (p == c) return j - k;
    }
  return std::nullopt;
}

}  // namespace

OffsetSummary SummariseOffsets(const std::vector<int64_t>& offsets_frames) {
  if (offsets_frames.empty()) return {};
  std::vector<int64_t> sorted = offsets_frames;
  std::sort(sorted.begin(), sorted.end());
  const size_t m = sorted.size();
  return {m % 2 ? static_cast<double>(sorted[m / 2]) : 0.5 * static_cast<double>(sorted[m / 2 - 1] + sorted[m / 2]),
          static_cast<double>(std::accumulate(sorted.begin(), sorted.end(), int64_t{0})) / static_cast<double>(m)};
}

std::vector<TransitionTiming> TimeTransitions(const std::vector<Action>& predicted,
                                              const std::vector<Action>& ground_truth, int window_frames) {
  if (predicted.size() != ground_truth.size())
    throw Error("transition timing", "", "predicted labels have " + std::to_string(predicted.size()) +
                                             " frames but the ground truth has " + std::to_string(ground_truth.size()));
  if (window_frames < 0) throw Error("transition timing", "", "window_frames must be >= 0");
  std::vector<TransitionTiming> out;
  for (const std::string& kind : KindOrder()) {
    out.emplace_back();
    out.back().kind = kind;
  }
  auto entry = [&](const std::string& kind) -> TransitionTiming& {
    return *std::find_if(out.begin(), out.end(), [&](const TransitionTiming& t) { return t.kind == kind; });
  };
  for (size_t k = 1; k < ground_truth.size(); ++k)
    for (bool angular : {false, true}) {
      const Change c{Part(ground_truth[k - 1], angular), Part(ground_truth[k], angular)};
      const std::string kind = KindOf(c, angular, ground_truth[k]);
      if (kind.empty()) continue;
      TransitionTiming& t = entry(kind);
      ++t.count;
      if (auto offset = NearestSameChange(predicted, c, angular, static_cast<int64_t>(k), window_frames))
        t.offsets_frames.push_back(*offset);
    }
  std::erase_if(out, [](const TransitionTiming& t) { return t.count == 0; });
  for (TransitionTiming& t : out) {
    const OffsetSummary s = SummariseOffsets(t.offsets_frames);
    t.median_frames = s.median_frames;
    t.mean_frames = s.mean_frames;
  }
  return out;
}

nlohmann::json ToJson(const std::vector<TransitionTiming>& timings) {
  nlohmann::json j = nlohmann::json::object();
  auto or_null = [](const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); };
  for (const TransitionTiming& t : timings)
    j[t.kind] = {{"count", t.count},
                 {"found", static_cast<int64_t>(t.offsets_frames.size())},
                 {"missed", t.Missed()},
                 {"offsets_frames", t.offsets_frames},
                 {"median_frames", or_null(t.median_frames)},
                 {"mean_frames", or_null(t.mean_frames)}};
  return j;
}

}  // namespace egonav::motion
