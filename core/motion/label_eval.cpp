#include "core/motion/label_eval.h"

#include <algorithm>

#include "core/util/error.h"

namespace egonav::motion {
namespace {
constexpr const char* kWhat = "label evaluation";

struct Segment {
  Action action;
  int64_t begin, end;  // [begin, end)
};

std::vector<Segment> Segments(const std::vector<Action>& a) {
  std::vector<Segment> out;
  for (size_t k = 0; k < a.size(); ++k) {
    if (out.empty() || !(out.back().action == a[k]))
      out.push_back({a[k], static_cast<int64_t>(k), static_cast<int64_t>(k)});
    out.back().end = static_cast<int64_t>(k) + 1;
  }
  return out;
}

double Iou(const Segment& a, const Segment& b) {
  int64_t inter = std::min(a.end, b.end) - std::max(a.begin, b.begin);
  if (inter <= 0) return 0;
  int64_t uni = std::max(a.end, b.end) - std::min(a.begin, b.begin);
  return static_cast<double>(inter) / static_cast<double>(uni);
}

template <typename T>
nlohmann::json OrNull(const std::optional<T>& x) {
  return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
}
}  // namespace

void LabelEvalOptions::Check() const {
  if (!(segment_iou > 0 && segment_iou <= 1))
    throw Error(kWhat, "", "field 'segment_iou' must be in (0, 1]");
  if (onset_before_frames < 0 || onset_after_frames < 0)
    throw Error(kWhat, "", "fields 'onset_before_frames' and 'onset_after_frames' must be >= 0");
  if (transition_window_frames < 0) throw Error(kWhat, "", "field 'transition_window_frames' must be >= 0");
}

LabelEvaluation EvaluateLabels(const std::vector<Action>& predicted,
                               const std::vector<Action>& ground_truth,
                               const LabelEvalOptions& options) {
  options.Check();
  if (predicted.size() != ground_truth.size())
    throw Error(kWhat, "", "predicted labels have " + std::to_string(predicted.size()) +
                               " frames but the ground truth has " +
                               std::to_string(ground_truth.size()));
  if (predicted.empty()) throw Error(kWhat, "", "no frames to evaluate");
  LabelEvaluation e;
  const int64_t n = static_cast<int64_t>(predicted.size());
  e.frames = n;

  int64_t correct = 0;
  for (int64_t k = 0; k < n; ++k) {
    const Action& g = ground_truth[static_cast<size_t>(k)];
    const Action& p = predicted[static_cast<size_t>(k)];
    ++e.confusion[static_cast<size_t>(g.Index())][static_cast<size_t>(p.Index())];
    if (g == p) ++correct;
    if ((g.linear == Linear::kForward && p.linear == Linear::kBackward) ||
        (g.linear == Linear::kBackward && p.linear == Linear::kForward))
      ++e.sign_flips;
  }
  e.accuracy = static_cast<double>(correct) / static_cast<double>(n);

  std::vector<Segment> gs = Segments(ground_truth), ps = Segments(predicted);
  e.gt_segments = static_cast<int64_t>(gs.size());
  e.predicted_segments = static_cast<int64_t>(ps.size());
  // Both lists are sorted by frame: sweep the predicted segments overlapping
  // each gt one, and match it to the best of those not matched yet. One to
  // one: below an IoU of 0.5 one long predicted segment could otherwise match
  // several gt ones (precision above 1).
  std::vector<bool> matched(ps.size(), false);
  size_t first = 0;
  for (const Segment& g : gs) {
    while (first < ps.size() && ps[first].end <= g.begin) ++first;
    size_t best = ps.size();
    double best_iou = -1;
    for (size_t j = first; j < ps.size() && ps[j].begin < g.end; ++j)
      if (!matched[j] && ps[j].action == g.action && Iou(ps[j], g) >= options.segment_iou && Iou(ps[j], g) > best_iou) {
        best = j;
        best_iou = Iou(ps[j], g);
      }
    if (best < ps.size()) {
      matched[best] = true;
      ++e.matched_segments;
    }
  }
  e.segment_precision = static_cast<double>(e.matched_segments) / static_cast<double>(ps.size());
  e.segment_recall = static_cast<double>(e.matched_segments) / static_cast<double>(gs.size());
  e.segment_f1 = 2.0 * static_cast<double>(e.matched_segments) /
                 static_cast<double>(gs.size() + ps.size());

  for (int64_t k = 1; k < n; ++k) {
    Angular turn = ground_truth[static_cast<size_t>(k)].angular;
    if (turn == Angular::kStraight || ground_truth[static_cast<size_t>(k - 1)].angular == turn) continue;
    ++e.turn_onsets;
    int64_t lo = std::max<int64_t>(0, k - options.onset_before_frames);
    int64_t hi = std::min<int64_t>(n - 1, k + options.onset_after_frames);
    bool found = false;
    for (int64_t j = lo; j <= hi && !found; ++j)
      if (predicted[static_cast<size_t>(j)].angular == turn) {
        e.onset_latencies_frames.push_back(j - k);
        found = true;
      }
    if (!found) ++e.missed_turn_onsets;
  }
  const OffsetSummary onsets = SummariseOffsets(e.onset_latencies_frames);
  e.onset_latency_mean_frames = onsets.mean_frames;
  e.onset_latency_median_frames = onsets.median_frames;
  if (!e.onset_latencies_frames.empty())
    e.onset_latency_max_frames = *std::max_element(e.onset_latencies_frames.begin(), e.onset_latencies_frames.end());
  e.transitions = TimeTransitions(predicted, ground_truth, options.transition_window_frames);
  return e;
}

nlohmann::json ToJson(const LabelEvaluation& e) {
  nlohmann::json confusion = nlohmann::json::array();
  for (const auto& row : e.confusion) confusion.push_back(row);
  nlohmann::json names = nlohmann::json::array();
  for (int i = 0; i < kNumActions; ++i) names.push_back(ToString(Action::FromIndex(i)));
  return {
      {"accuracy", e.accuracy},
      {"confusion", confusion},
      {"segment_f1", e.segment_f1},
      {"turn_onset_latency_frames", OrNull(e.onset_latency_median_frames)},
      {"detail",
       {{"frames", e.frames},
        {"action_names", names},
        {"segments",
         {{"ground_truth", e.gt_segments},
          {"predicted", e.predicted_segments},
          {"matched", e.matched_segments},
          {"precision", e.segment_precision},
          {"recall", e.segment_recall},
          {"f1", e.segment_f1}}},
        {"turn_onsets",
         {{"count", e.turn_onsets},
          {"detected", static_cast<int64_t>(e.onset_latencies_frames.size())},
          {"missed", e.missed_turn_onsets},
          {"latencies_frames", e.onset_latencies_frames},
          {"mean_frames", OrNull(e.onset_latency_mean_frames)},
          {"median_frames", OrNull(e.onset_latency_median_frames)},
          {"max_frames", OrNull(e.onset_latency_max_frames)}}},
        {"sign_flips", e.sign_flips},
        {"transitions", ToJson(e.transitions)}}}};
}

}  // namespace egonav::motion
