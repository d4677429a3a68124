#include <algorithm>

#include "core/motion/motion_pipeline.h"
#include "core/util/error.h"

namespace egonav::motion {

Action Discretize(double v, double w_rad_s, const MotionOptions& options, double fps) {
  Action a;
  if (v > options.forward_threshold)
    a.linear = Linear::kForward;
  else if (v < options.backward_threshold)
    a.linear = Linear::kBackward;
  a.angular = DiscretizeTurn(w_rad_s, options.TurnThresholdRadPerSecond(fps));
  return a;
}

Angular DiscretizeTurn(double w_rad_s, double threshold_rad_s) {
  if (w_rad_s > threshold_rad_s) return Angular::kLeft;
  if (w_rad_s < -threshold_rad_s) return Angular::kRight;
  return Angular::kStraight;
}

std::vector<Angular> DiscretizeTurns(const std::vector<double>& w_rad_s,
                                     const std::vector<double>& start_threshold_rad_s, double release_fraction) {
  std::vector<Angular> out(w_rad_s.size(), Angular::kStraight);
  Angular turning = Angular::kStraight;
  double release = 0;
  for (size_t k = 0; k < w_rad_s.size(); ++k) {
    const double w = w_rad_s[k];
    const bool holds = (turning == Angular::kLeft && w > release) || (turning == Angular::kRight && w < -release);
    const Angular started = DiscretizeTurn(w, start_threshold_rad_s[k]);
    if (started != Angular::kStraight && started != turning) {
      turning = started;
      release = release_fraction * start_threshold_rad_s[k];
    } else if (!holds && started == Angular::kStraight) {
      turning = Angular::kStraight;
    }
    out[k] = turning;
  }
  return out;
}

std::vector<Angular> HoldWalkingTurns(const std::vector<Angular>& turns, const std::vector<Linear>& linear,
                                      int hold_frames) {
  if (turns.size() != linear.size())
    throw Error("motion pipeline", "", "turns and linear labels must have the same length");
  std::vector<Angular> out = turns;
  auto walks = [&](size_t k) { return linear[k] != Linear::kStop; };
  for (size_t k = 1; k < turns.size(); ++k) {
    const Angular turn = turns[k - 1];
    if (turn == Angular::kStraight || turns[k] != Angular::kStraight || !walks(k - 1)) continue;
    for (size_t j = k; j < turns.size() && j < k + static_cast<size_t>(std::max(hold_frames, 0)); ++j) {
      if (turns[j] != Angular::kStraight || !walks(j)) break;
      out[j] = turn;
    }
  }
  return out;
}

std::vector<Action> ModeFilter(const std::vector<Action>& actions, int min_run) {
  struct Run {
    Action action;
    size_t begin, length;
  };
  std::vector<Run> runs;
  for (size_t k = 0; k < actions.size(); ++k) {
    if (runs.empty() || !(runs.back().action == actions[k]))
      runs.push_back({actions[k], k, 0});
    ++runs.back().length;
  }
  if (runs.empty()) return {};
  const size_t min_len = static_cast<size_t>(std::max(min_run, 1));
  // Leading short runs: the first run that is long enough (else the longest).
  auto first_long = std::find_if(runs.begin(), runs.end(),
                                 [&](const Run& r) { return r.length >= min_len; });
  if (first_long == runs.end())
    first_long = std::max_element(runs.begin(), runs.end(),
                                  [](const Run& a, const Run& b) { return a.length < b.length; });
  Action current = first_long->action;
  std::vector<Action> out(actions.size());
  for (const Run& run : runs) {
    // `current` is the final action of the preceding run.
    if (run.length >= min_len && run.begin >= first_long->begin) current = run.action;
    std::fill(out.begin() + static_cast<long>(run.begin),
              out.begin() + static_cast<long>(run.begin + run.length), current);
  }
  return out;
}

std::vector<Action> HoldOverUnmeasured(std::vector<Action> actions, const std::vector<bool>& measured) {
  if (measured.size() != actions.size())
    throw Error("hold over unmeasured", "", "the measured flags must be as many as the actions");
  const auto first = std::find(measured.begin(), measured.end(), true);
  if (first == measured.end()) return actions;
  Action held = actions[static_cast<size_t>(first - measured.begin())];
  for (size_t k = 0; k < actions.size(); ++k) {
    if (measured[k]) held = actions[k];
    else actions[k] = held;
  }
  return actions;
}

}  // namespace egonav::motion
