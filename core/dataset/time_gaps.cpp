#include "core/dataset/time_gaps.h"

#include <algorithm>
#include <cstdio>

namespace egonav::dataset {

std::vector<TimeGap> FindTimeGaps(const Session& session) {
  const std::vector<FrameRecord>& frames = session.frames;
  if (frames.size() < 3) return {};
  std::vector<double> steps;
  steps.reserve(frames.size() - 1);
  for (size_t k = 1; k < frames.size(); ++k) steps.push_back(frames[k].t_s - frames[k - 1].t_s);
  // The lower median: of three frames' two steps, the shorter (one jump is
  // then found beside one ordinary step).
  std::vector<double> sorted = steps;
  const auto median = sorted.begin() + static_cast<std::ptrdiff_t>((sorted.size() - 1) / 2);
  std::nth_element(sorted.begin(), median, sorted.end());
  const double limit_s = std::max(kTimeGapMedianFactor * *median, kMinTimeGapS);
  std::vector<TimeGap> gaps;
  for (size_t k = 0; k < steps.size(); ++k)
    if (steps[k] > limit_s) gaps.push_back({k + 1, steps[k]});
  return gaps;
}

std::string TimeGapWarning(const Session& session, const std::vector<TimeGap>& gaps) {
  if (gaps.empty()) return {};
  const TimeGap& largest =
      *std::max_element(gaps.begin(), gaps.end(), [](const TimeGap& a, const TimeGap& b) { return a.gap_s < b.gap_s; });
  const FrameRecord& after = session.frames[largest.position];
  char line[320];
  std::snprintf(line, sizeof line,
                "the frame times jump %zu time%s (the largest a step of %.2f s between frames, to frame %lld at "
                "%.2f s): frames dropped or clips joined; VO measures each jump as one step, and exports at a "
                "fixed rate repeat the frames either side of it",
                gaps.size(), gaps.size() == 1 ? "" : "s", largest.gap_s,
                static_cast<long long>(after.index), after.t_s);
  return line;
}

}  // namespace egonav::dataset
