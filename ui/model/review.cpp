#include "ui/model/review.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "core/dataset/episodes.h"
#include "core/dataset/time_gaps.h"
#include "core/util/text.h"

namespace egonav::ui {

const char* ToString(ReviewKind kind) {
  switch (kind) {
    case ReviewKind::kVoFailure: return "vo_failure";
    case ReviewKind::kLabelFlicker: return "label_flicker";
    case ReviewKind::kTurnWithoutRotation: return "turn_without_rotation";
    case ReviewKind::kNoInstruction: return "no_instruction";
    case ReviewKind::kWeakVo: return "weak_vo";
    case ReviewKind::kTimeGap: return "time_gap";
  }
  return "?";
}

ReviewStats ComputeReviewStats(const dataset::Session& s, const std::vector<motion::Action>& labels,
                               const std::optional<dataset::FrameRange>& only) {
  ReviewStats stats;
  stats.session_frames = static_cast<int64_t>(s.frames.size());
  const auto sources = s.FinalSources();
  const std::vector<bool> in_episodes = only ? std::vector<bool>{} : dataset::FramesInEpisodes(s);
  for (size_t k = 0; k < s.frames.size(); ++k) {
    if (only ? !only->Contains(s.frames[k].index) : !in_episodes[k]) continue;
    if (k < labels.size()) ++stats.action_frames[labels[k].Index()];
    if (k < sources.size() && sources[k] == dataset::LabelSource::kManual) ++stats.corrected_frames;
    const double dt = k + 1 < s.frames.size() ? s.frames[k + 1].t_s - s.frames[k].t_s
                                              : (s.source.fps > 0 ? 1.0 / s.source.fps : 0.0);
    const int status = static_cast<int>(s.frames[k].vo.status);
    if (status >= 0 && status < 5) stats.status_seconds[status] += std::max(0.0, dt);
  }
  return stats;
}

std::vector<ReviewItem> FindReviewItems(const dataset::Session& s, const std::vector<motion::Action>& labels,
                                        const ReviewOptions& o) {
  std::vector<ReviewItem> items;
  const size_t n = std::min(s.frames.size(), labels.size());
  const double fps = s.source.fps > 0 ? s.source.fps : 30.0;
  char note[128];
  // VO failure runs.
  for (size_t k = 0; k < n;) {
    if (s.frames[k].vo.status != vo::FrameStatus::kFailed) {
      ++k;
      continue;
    }
    size_t e = k;
    while (e < n && s.frames[e].vo.status == vo::FrameStatus::kFailed) ++e;
    if (static_cast<int64_t>(e - k) >= o.min_failure_frames) {
      const double t_end = e < n ? s.frames[e].t_s : s.frames[n - 1].t_s + 1.0 / fps;  // the last frame's end
      std::snprintf(note, sizeof(note), "VO failed for %.2f s", t_end - s.frames[k].t_s);
      items.push_back({ReviewKind::kVoFailure, {s.frames[k].index, s.frames[e - 1].index + 1}, note, ""});
    }
    k = e;
  }
  // Weak VO: runs of tracking measured frames on few inliers (a ratio VO did
  // not give, NaN, is not weak). A run lasts until the next measured frame
  // that is not weak: the interpolated frames before it belong to the run.
  auto weak = [&](const vo::FrameDiagnostics& d) {
    return d.measured && (d.status == vo::FrameStatus::kOk || d.status == vo::FrameStatus::kLowParallax) &&
           d.inlier_ratio < o.weak_vo_inlier_ratio;
  };
  for (size_t k = 0; k < n;) {
    if (!weak(s.frames[k].vo)) {
      ++k;
      continue;
    }
    size_t end = k + 1, measured = 1;
    double ratio_sum = s.frames[k].vo.inlier_ratio;
    for (; end < n; ++end) {
      const vo::FrameDiagnostics& d = s.frames[end].vo;
      if (!d.measured) continue;
      if (!weak(d)) break;
      ++measured;
      ratio_sum += d.inlier_ratio;
    }
    const double t_end = end < n ? s.frames[end].t_s : s.frames[n - 1].t_s + 1.0 / fps;
    const double seconds = t_end - s.frames[k].t_s;
    if (seconds >= o.min_weak_vo_s) {
      std::snprintf(note, sizeof(note), "VO on %.0f %% inliers for %.2f s", 100 * ratio_sum / measured, seconds);
      items.push_back({ReviewKind::kWeakVo, {s.frames[k].index, s.frames[end - 1].index + 1}, note, ""});
    }
    k = end;
  }
  // Jumps in the frame times: the two frames either side, whose step VO
  // measured as one and whose pictures an export repeats across the jump.
  for (const dataset::TimeGap& gap : dataset::FindTimeGaps(s)) {
    if (gap.position >= n) continue;
    std::snprintf(note, sizeof(note), "a step of %.2f s between frames: frames dropped or clips joined", gap.gap_s);
    items.push_back({ReviewKind::kTimeGap, {s.frames[gap.position - 1].index, s.frames[gap.position].index + 1}, note, ""});
  }
  // Flicker: flicker_changes label changes within flicker_window_s, merged
  // while the next follows within window / (changes - 1) (a short run). The
  // span is the short runs between the changes, so that painting it over
  // fixes the flicker and nothing else: a change a long run away at either
  // end is an ordinary transition (it had started the span, and a digit on
  // the span relabelled the correct frames before the flicker).
  std::vector<size_t> changes;
  for (size_t k = 1; k < n; ++k)
    if (!(labels[k] == labels[k - 1])) changes.push_back(k);
  const double short_run_s = o.flicker_window_s / std::max(1, o.flicker_changes - 1);
  const auto t_of = [&](size_t change) { return s.frames[changes[change]].t_s; };
  for (size_t i = 0; i + o.flicker_changes <= changes.size();) {
    const size_t j = i + o.flicker_changes - 1;
    if (t_of(j) - t_of(i) > o.flicker_window_s) {
      ++i;
      continue;
    }
    size_t last = j;
    while (last + 1 < changes.size() && t_of(last + 1) - t_of(last) <= short_run_s) ++last;
    size_t first = i, end = last;
    while (first < end && t_of(first + 1) - t_of(first) > short_run_s) ++first;
    while (end > first && t_of(end) - t_of(end - 1) > short_run_s) --end;
    std::snprintf(note, sizeof(note), "%zu label changes in %.2f s", end - first + 1, t_of(end) - t_of(first));
    items.push_back({ReviewKind::kLabelFlicker, {s.frames[changes[first]].index, s.frames[changes[end]].index}, note, ""});
    i = last + 1;
  }
  // Turn runs with little measured rotation, each against the threshold that
  // starts it: a turn on the spot against the in-place one (0.4 rad/s in the
  // default preset), a walking turn against the walking one.
  for (size_t k = 0; k < n;) {
    const motion::Angular a = labels[k].angular;
    const bool stopped = labels[k].linear == motion::Linear::kStop;
    size_t e = k;
    while (e < n && labels[e].angular == a && (labels[e].linear == motion::Linear::kStop) == stopped) ++e;
    const double turn_thr = s.motion.TurnThresholdRadPerSecond(fps, stopped);
    if (a != motion::Angular::kStraight && static_cast<int64_t>(e - k) >= o.min_turn_frames) {
      double sum = 0;
      for (size_t m = k; m < e; ++m) sum += std::abs(s.frames[m].signals.w_raw);
      const double mean = sum / (e - k);
      if (mean < o.turn_rotation_fraction * turn_thr) {
        std::snprintf(note, sizeof(note), "turn label, mean |w| %.2f rad/s (threshold %.2f)", mean, turn_thr);
        items.push_back({ReviewKind::kTurnWithoutRotation, {s.frames[k].index, s.frames[e - 1].index + 1}, note, ""});
      }
    }
    k = e;
  }
  // Episodes a language-conditioned policy cannot train on yet (the ALOHA
  // export refuses them): found before the export fails.
  for (const dataset::Episode& e : s.episodes)
    if (Trimmed(e.instruction).empty())
      items.push_back({ReviewKind::kNoInstruction, e.range, "episode " + e.id + ": set its instruction (Episodes tab)", e.id});
  // Spans outside every episode do not export: not worth a look (trimmed
  // off, or between episodes). A session without episodes keeps them all.
  if (!s.episodes.empty())
    std::erase_if(items, [&](const ReviewItem& item) {
      return std::none_of(s.episodes.begin(), s.episodes.end(), [&](const dataset::Episode& e) {
        return item.range.begin < e.range.end && e.range.begin < item.range.end;
      });
    });
  std::sort(items.begin(), items.end(), ReviewOrder);
  return items;
}

bool ReviewOrder(const ReviewItem& a, const ReviewItem& b) {
  return std::tie(a.range.begin, a.kind, a.range.end, a.episode_id, a.note) <
         std::tie(b.range.begin, b.kind, b.range.end, b.episode_id, b.note);
}

std::vector<ReviewItem> FilterReviewItems(const std::vector<ReviewItem>& items, const ReviewFilter& filter) {
  std::vector<ReviewItem> kept;
  for (const ReviewItem& item : items)
    if ((!filter.kind || item.kind == *filter.kind) &&
        (!filter.within || (item.range.begin < filter.within->end && filter.within->begin < item.range.end)))
      kept.push_back(item);
  return kept;
}

size_t StepReviewQueue(const std::vector<ReviewItem>& queue, const std::optional<ReviewItem>& current, int dir) {
  const size_t n = queue.size();
  if (!current) return dir > 0 ? 0 : n - 1;
  const auto at = std::find(queue.begin(), queue.end(), *current);
  if (at != queue.end()) {
    const auto i = static_cast<size_t>(at - queue.begin());
    return dir > 0 ? (i + 1) % n : (i + n - 1) % n;
  }
  const auto after = std::find_if(queue.begin(), queue.end(),
                                  [&](const ReviewItem& item) { return ReviewOrder(*current, item); });
  const auto first_after = static_cast<size_t>(after - queue.begin());  // n: none
  return dir > 0 ? first_after % n : (first_after + n - 1) % n;
}

}  // namespace egonav::ui
